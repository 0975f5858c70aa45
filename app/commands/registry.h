// Self-registering subcommands. A command file defines
//   static void setup(CLI::App& app);   // adds the subcommand, its options and callback
//   FALA_COMMAND(setup);
// and main.cpp calls every registered setup in name order. Exit codes are
// fala::ExitCode (core/include/fala/core/error.h).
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

}  // namespace fala::cli

#define FALA_CONCAT_(a, b) a##b
#define FALA_CONCAT(a, b) FALA_CONCAT_(a, b)
#define FALA_COMMAND(setup) \
  static const ::fala::cli::Registrar FALA_CONCAT(falaRegistrar_, __LINE__)(__FILE__, setup)
