// Self-registering subcommands. A command file defines
//   static void setup(CLI::App& app);   // adds the subcommand, its options and callback
//   FALA_COMMAND(setup);
// and main.cpp calls every registered setup in name order.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace fala::cli {

using Setup = void (*)(CLI::App&);

struct Registry {
  static std::vector<std::pair<std::string, Setup>>& all() {
    static std::vector<std::pair<std::string, Setup>> commands;
    return commands;
  }
};

struct Registrar {
  Registrar(const char* file, Setup setup) { Registry::all().emplace_back(file, setup); }
};

/// Exit codes of the `fala` binary.
enum ExitCode : int {
  kOk = 0,
  kFailure = 1,       ///< a check failed (verify found problems, etc.)
  kInputError = 2,    ///< bad input file, protocol or option
  kSystemError = 3,   ///< I/O, GL, codec or other environment failure
  kInterrupted = 130,
};

}  // namespace fala::cli

#define FALA_CONCAT_(a, b) a##b
#define FALA_CONCAT(a, b) FALA_CONCAT_(a, b)
#define FALA_COMMAND(setup) \
  static const ::fala::cli::Registrar FALA_CONCAT(falaRegistrar_, __LINE__)(__FILE__, setup)
