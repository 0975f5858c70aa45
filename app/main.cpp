// fala — speech-synchronized 3D talking head for Brazilian Portuguese and its
// audiovisual intelligibility-experiment platform. This file only parses the
// command line, runs one subcommand and maps errors to exit codes.
#include <algorithm>
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "fala/core/error.h"
#include "fala/core/version.h"

#include "commands/registry.h"

int main(int argc, char** argv) {
  using namespace fala;
  CLI::App app{
      "fala: a Brazilian Portuguese talking head (De Martino & Violaro) and the\n"
      "audiovisual intelligibility experiment that evaluates it.",
      "fala"};
  app.require_subcommand(1);
  app.set_version_flag("-V,--version", versionLine());
  auto& commands = cli::Registry::all();
  std::sort(commands.begin(), commands.end());
  for (const auto& entry : commands) entry.second(app);

  if (argc < 2) {  // no subcommand: show what there is
    std::fputs(app.help().c_str(), stderr);
    return kExitInputError;
  }
  try {
    app.parse(argc, argv);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitInputError;
  } catch (const std::exception& e) {
    const ErrorReport report = reportError(e);
    std::fprintf(stderr, "fala: %s\n", report.text.c_str());
    return report.exitCode;
  }
}
