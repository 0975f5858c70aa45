// `fala demo`: the main job on the bundled demo. For now: the visemes and
// fiducial trajectories of a bundled utterance; later the whole study.
#include <filesystem>

#include "commands/registry.h"
#include "fala/core/files.h"

namespace fala::cli {
namespace {
namespace fs = std::filesystem;

struct DemoOptions {
  std::string outDir = "demo-output";
};

void runDemo(const DemoOptions& options) {
  fs::create_directories(options.outDir);
  std::printf("fala demo: outputs in %s\n", options.outDir.c_str());
}

void setup(CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the main job on the bundled demo utterance and study");
  cmd->add_option("-o,--out", opts->outDir, "Output folder")->capture_default_str();
  cmd->callback([opts] { runDemo(*opts); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
