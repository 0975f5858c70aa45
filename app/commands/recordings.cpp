// `fala recordings prepare <raw-dir> -o <rec-dir> --protocol <p>`: a lab's own
// takes → the recordings folder of the protocol (docs/recordings.md).
#include <cstdio>
#include <memory>

#include "fala/recordings/prepare.h"
#include "fala/stimuli/protocol.h"

#include "commands/registry.h"

namespace fala::cli {
namespace {

struct Options {
  std::string rawDir;
  std::string outDir;
  std::string protocol;
  double preroll_s = 0.25;
  double postroll_s = 0.25;
  bool refine = true;
};

void run(const Options& o) {
  const stimuli::Protocol protocol = stimuli::loadProtocol(o.protocol);
  recordings::PrepareOptions options;
  if (!(o.preroll_s >= 0) || !(o.postroll_s >= 0))
    throw InputError({"", 0, "--preroll"}, "expected a duration >= 0 s");
  options.preroll_s = o.preroll_s;
  options.postroll_s = o.postroll_s;
  options.align.refine = o.refine;
  const auto reports = recordings::prepareRecordings(
      protocol, o.rawDir, o.outDir, options,
      [](const recordings::TakeReport& r) { std::printf("%s\n", r.describe().c_str()); });
  std::printf("%zu takes prepared into %s (the same lines are in prepare-log.txt there)\n", reports.size(),
              o.outDir.c_str());
  std::error_code ec;
  const bool same = protocol.speech.source == stimuli::SpeechSource::Recordings &&
                    std::filesystem::equivalent(protocol.speech.recordings.folderPath, o.outDir, ec);
  if (!same)
    std::printf(
        "note: to build from them, set [speech] source = \"recordings\" and [speech.recordings] folder to "
        "this folder (relative to %s)\n",
        o.protocol.c_str());
}

void setup(CLI::App& app) {
  CLI::App* rec = app.add_subcommand("recordings", "A lab's own speaker: raw takes to a recordings folder");
  rec->require_subcommand(1);
  auto o = std::make_shared<Options>();
  CLI::App* prepare = rec->add_subcommand(
      "prepare",
      "One take per item (<item>.<ext>: a video FFmpeg reads, or a sound file, or both with a clap):\n"
      "finds the carrier onset (after a clap if there is one), cuts sound and video at the same instant,\n"
      "crops and scales the video to the protocol's size and rate, and writes phone and word TextGrids\n"
      "by aligning the take to its text (docs/recordings.md). Every step is printed.");
  prepare->add_option("raw-dir", o->rawDir, "Folder of the raw takes")->required();
  prepare->add_option("-o,--out", o->outDir, "The recordings folder to write")->required();
  prepare
      ->add_option("-p,--protocol", o->protocol, "The study's protocol (items, carrier, video size and rate)")
      ->required();
  prepare->add_option("--preroll", o->preroll_s, "Seconds kept before the carrier onset")
      ->capture_default_str();
  prepare->add_option("--postroll", o->postroll_s, "Seconds kept after the speech")->capture_default_str();
  prepare->add_flag("!--no-refine", o->refine, "Keep the DTW boundaries as they are (no refinement)");
  prepare->callback([o] { run(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
