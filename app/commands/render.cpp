// `fala render`: a talking-head clip for an utterance (audio + timed phones).
#include <cstdio>

#include "fala/compose/talking_head.h"
#include "fala/face/arkit_rig.h"
#include "fala/media/audio.h"
#include "fala/phonetics/transcription_io.h"

#include "commands/options.h"
#include "commands/progress.h"
#include "commands/registry.h"

namespace fala::cli {
namespace {

struct Options : HeadOptions, LifeOptions {
  std::string audio, phones, fps = "30", size = "640x480", out, frames;
};

void run(const Options& o) {
  // The head first: a missing or bad head or landmarks file is reported before any other work.
  compose::Head loaded = compose::loadHead(
      o.head, o.landmarks.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.landmarks));
  const media::FrameRate fps = media::FrameRate::fromDouble(parseFps(o.fps));
  const compose::FrameSize size = compose::parseSize(o.size);
  phonetics::ReadOptions read;
  read.phoneTier = o.phoneTier;
  const phonetics::Transcription phones = phonetics::readTranscription(o.phones, read);
  const media::AudioBuffer audio = media::readAudio(o.audio);
  const visemes::VisemeModel model = loadModel(o.model);
  compose::ClipOptions clip;
  clip.fps = fps;
  clip.trajectory = trajectoryOptions(o.timing, model);
  compose::checkAudioCoversTranscription(audio, o.audio, phones, clip);  // fail before the slow set-up
  if (!o.frames.empty()) clip.framesDir = o.frames;
  clip.faceLife = parseFaceLife(o.faceLife, o.lifeSeed);
  const render::CameraPreset camera = render::parseCameraPreset(o.camera, "--camera");
  ProgressBar bar("render");
  clip.progress = [&](int64_t done, int64_t total) { bar.update(done, total); };
  compose::TalkingHead head(std::move(loaded), size, {}, o.samples);
  head.setCameraPreset(camera);
  head.renderClip(audio, o.audio, phones, model, o.out, clip);
  bar.finish();
  if (const std::string credit = face::headCredit(o.head); !credit.empty())
    std::printf("head: %s\n", credit.c_str());
  if (head.animator().isArkit()) {
    const face::FiducialErrorStats& e = head.animator().fiducialErrors();
    std::printf(
        "ARKit head (%zu blendshapes solved): fiducial error %.3f mm RMS over %lld frames, worst frame %.3f "
        "mm\n",
        head.animator().arkit()->solvedShapes().size(), e.rms_mm(), static_cast<long long>(e.frames),
        e.worstFrame_mm);
  }
  std::printf(
      "wrote %s: %.3f s of audio, %dx%d at %d/%d fps, model %s, %s timing; %lld frames rendered, %lld "
      "repeating the previous one\n",
      o.out.c_str(), audio.duration_s(), size.width, size.height, fps.num, fps.den, model.name().c_str(),
      o.timing.c_str(), static_cast<long long>(head.lastCounts().rendered),
      static_cast<long long>(head.lastCounts().reused));
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render the talking head for an utterance: Matroska with lossless FFV1 video and the input's PCM\n"
      "audio, bit-identical. The video covers the audio rounded up to whole frames; frame k is at k / fps.");
  cmd->add_option("--audio", o->audio, "The utterance's audio (any file libsndfile reads)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--phones", o->phones, "Its timed phones: TextGrid, .lab or phone-duration text")
      ->required()
      ->check(CLI::ExistingFile);
  addHeadOptions(*cmd, *o);
  addLifeOptions(*cmd, *o);
  addSamplesOption(*cmd, o->samples);
  cmd->add_option("--fps", o->fps, "Frame rate: 30, 29.97 or 30000/1001")->capture_default_str();
  cmd->add_option("--size", o->size, "Frame size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("-o,--out", o->out, "Output clip (.mkv)")->required();
  cmd->add_option("--frames", o->frames, "Also write every frame as PNG into this folder");
  cmd->callback([o] { run(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
