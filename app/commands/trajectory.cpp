// `fala trajectory <transcription>`: fiducial-point trajectories sampled per frame, as CSV.
#include "fala/motion/trajectory.h"

#include <cstdio>

#include "fala/core/files.h"

#include "commands/options.h"
#include "commands/registry.h"
#include "commands/tables.h"

namespace fala::cli {
namespace {

struct Options {
  std::string transcription;
  std::string fps = "30";
  std::string model = "cdv";
  std::string phoneTier;
  std::string timing = "physiological";
  std::string out = "-";
};

void run(const Options& o) {
  const double fps = parseFps(o.fps);
  const Utterance u = readUtterance(o.transcription, o.phoneTier, o.model, o.timing);
  const std::string text =
      trajectoryTable(u.trajectory(), fps, motion::framesCovering(u.transcription.end_s(), fps));
  if (o.out == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
  } else {
    writeFileAtomic(o.out, text);
  }
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "trajectory",
      "Write the trajectories of the fiducial points P1 (upper lip), P2 (left mouth corner),\n"
      "P3 (lower lip) and P4 (chin) as CSV, one row per video frame k at t_s = k / fps:\n"
      "t_s,P1x,P1y,P1z,...,P4z in millimetres from the rest posture (x speaker's left,\n"
      "y up, z forward). Frames cover the transcription, rounded up to whole frames.");
  cmd->add_option("transcription", o->transcription, "TextGrid, HTK/MFA .lab, or phone-duration text")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--fps", o->fps, "Frame rate: 30, 29.97 or 30000/1001")->capture_default_str();
  cmd->add_option("-m,--model", o->model, "Viseme model: cdv, civ, or a model file")->capture_default_str();
  cmd->add_option("--phone-tier", o->phoneTier, "TextGrid tier with the phones");
  addTimingOption(*cmd, o->timing);
  cmd->add_option("-o,--out", o->out, "Output CSV ('-' for standard output)")->capture_default_str();
  cmd->callback([o] { run(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
