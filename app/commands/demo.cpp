// `fala demo`: the main job on the bundled demo. At this stage: the visemes
// and fiducial trajectories of the bundled utterance "Eu falo papa", with
// both viseme models, as tables and a plot.
#include <cstdio>
#include <filesystem>

#include "fala/compose/talking_head.h"
#include "fala/core/files.h"
#include "fala/media/audio.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/plots/trajectory_plot.h"
#include "fala/visemes/viseme.h"

#include "commands/registry.h"
#include "commands/tables.h"

namespace fala::cli {
namespace {
namespace fs = std::filesystem;

struct DemoOptions {
  std::string outDir = "demo-output";
  double fps = 30.0;
};

void writeModelOutputs(const phonetics::Transcription& t, const std::string& modelName,
                       const DemoOptions& o) {
  const visemes::VisemeModel model = visemes::VisemeModel::builtin(modelName);
  const visemes::VisemeTrack track = visemes::assignVisemes(t, model);
  const auto trajectory = motion::FiducialTrajectory::build(track);
  const fs::path dir = o.outDir;
  writeFileAtomic(dir / ("visemes-" + modelName + ".tsv"), visemeTable(track, true));
  writeFileAtomic(dir / ("trajectory-" + modelName + ".csv"),
                  trajectoryTable(trajectory, o.fps, motion::framesCovering(t.end_s(), o.fps)));
  plots::plotTrajectory(trajectory, track, dir / ("trajectory-" + modelName + ".png"),
                        "\"Eu falo papa\" - fiducial trajectories, model " + modelName);
  std::printf("  %-4s %zu phones -> visemes-%s.tsv, trajectory-%s.csv (%.0f fps), trajectory-%s.png\n",
              modelName.c_str(), track.size(), modelName.c_str(), modelName.c_str(), o.fps,
              modelName.c_str());
}

// The talking-head clip of the utterance: the bundled audio (fala's synthetic
// speech-like track made by tools/make_demo_audio.cpp, docs/clips.md) with the default head, cdv model.
void renderDemoClip(const phonetics::Transcription& t, const DemoOptions& o) {
  const fs::path wav = findDataFile("demo/eu-falo-papa.wav");
  const fs::path clip = fs::path(o.outDir) / "eu-falo-papa.mkv";
  compose::ClipOptions options;
  options.fps = media::FrameRate::fromDouble(o.fps);
  compose::TalkingHead head(compose::loadHead("default"), compose::FrameSize{640, 480});
  head.renderClip(media::readAudio(wav), wav.string(), t, visemes::VisemeModel::builtin("cdv"), clip,
                  options);
  std::printf("  clip %s: the default head speaking it (640x480, %.0f fps, FFV1 + PCM)\n",
              clip.string().c_str(), o.fps);
}

void runDemo(const DemoOptions& o) {
  fs::create_directories(o.outDir);
  const fs::path utterance = findDataFile("demo/eu-falo-papa.TextGrid");
  const phonetics::Transcription t = phonetics::readTranscription(utterance);
  std::printf("fala demo: the bundled utterance \"Eu falo papa\" (%.2f s, %zu phones)\n", t.end_s(),
              t.phones.size());
  for (const char* model : {"cdv", "civ"}) writeModelOutputs(t, model, o);
  renderDemoClip(t, o);
  std::printf("outputs in %s/\n", o.outDir.c_str());
}

void setup(CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the main job on the bundled demo utterance");
  cmd->add_option("-o,--out", opts->outDir, "Output folder")->capture_default_str();
  cmd->callback([opts] { runDemo(*opts); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
