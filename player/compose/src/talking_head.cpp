#include "fala/compose/talking_head.h"

#include <charconv>
#include <cstdio>

#include "fala/core/error.h"
#include "fala/face/default_head.h"
#include "fala/face/landmarks_io.h"
#include "fala/motion/trajectory.h"

namespace fala::compose {
namespace fs = std::filesystem;
constexpr const char* kDefaultHeadName = "default head";

Head loadHead(const std::string& pathOrDefault, const std::optional<fs::path>& landmarks) {
  if (pathOrDefault.empty() || pathOrDefault == "default") {
    // The default head carries its own landmarks; a landmarks file for it is
    // a mistake (it would otherwise be silently ignored).
    if (landmarks)
      throw InputError({landmarks->string(), 0, "--landmarks"},
                       "a landmarks file applies to a glTF head given with --head; the default head has "
                       "its own landmarks (docs/default-head.md)");
    face::DefaultHead h = face::makeDefaultHead();
    return Head{std::move(h.mesh), h.landmarks, kDefaultHeadName};
  }
  face::LoadedHead h = face::loadHead(pathOrDefault, landmarks);
  return Head{std::move(h.mesh), h.landmarks, pathOrDefault};
}

FrameSize parseSize(const std::string& text, const std::string& option) {
  FrameSize s;
  const size_t x = text.find('x');
  bool ok = x != std::string::npos;
  if (ok) {
    const char* b = text.data();
    ok = std::from_chars(b, b + x, s.width).ptr == b + x &&
         std::from_chars(b + x + 1, b + text.size(), s.height).ptr == b + text.size();
  }
  if (!ok || s.width < 16 || s.height < 16 || s.width > 8192 || s.height > 8192) {
    throw InputError({"", 0, option},
                     "expected a frame size WIDTHxHEIGHT between 16x16 and 8192x8192, got '" + text + "'");
  }
  return s;
}

void checkAudioCoversTranscription(const media::AudioBuffer& audio, const std::string& audioName,
                                   const phonetics::Transcription& t, const ClipOptions& o) {
  const double audio_s = audio.duration_s(), phones_s = t.end_s();
  char buf[512];
  if (audio.frames() == 0) throw InputError({audioName}, "the audio file has no samples");
  if (phones_s > audio_s + o.audioShortTolerance_s) {
    std::snprintf(buf, sizeof buf,
                  "the audio (%.3f s) is shorter than its transcription %s (%.3f s): they are not the same "
                  "utterance, or one of them is cut",
                  audio_s, t.sourceFile.c_str(), phones_s);
    throw InputError({audioName}, buf);
  }
  if (audio_s > phones_s + o.maxAudioExcess_s) {
    std::snprintf(
        buf, sizeof buf,
        "the audio (%.3f s) is %.3f s longer than its transcription %s (%.3f s): transcribe the whole "
        "file (silence as a pause) or trim the audio",
        audio_s, audio_s - phones_s, t.sourceFile.c_str(), phones_s);
    throw InputError({audioName}, buf);
  }
}

TalkingHead::TalkingHead(Head head, FrameSize size, face::RigOptions rigOptions)
    : head_(std::move(head)),
      animator_([&] {
        if (rigOptions.sourceName.empty()) rigOptions.sourceName = head_.name;
        return face::HeadAnimator(head_.mesh, head_.landmarks, rigOptions);
      }()),
      renderer_(render::OffscreenOptions{size.width, size.height}) {
  renderer_.setMesh(head_.mesh);
  setCullBackFaces(head_.name == kDefaultHeadName);
  camera_ = render::frameFace(head_.landmarks, renderer_.aspect());
}

void TalkingHead::setCameraPreset(render::CameraPreset preset) {
  camera_ = render::framePreset(head_.landmarks, renderer_.aspect(), preset);
}

render::Image TalkingHead::renderPosture(const visemes::Posture& posture, const motion::FaceLifeFrame* life) {
  animator_.pose(posture, life, deformed_);
  renderer_.updateMesh(deformed_);
  render::Image out;
  renderer_.render(camera_, out);
  return out;
}

void TalkingHead::renderFrames(const PostureAt& postureAt, int64_t count,
                               const FramePipeline::Consumer& consumer, const LifeAt& lifeAt) {
  FramePipeline pipeline(consumer);
  animator_.reset();
  for (int64_t k = 0; k < count; ++k) {
    const motion::FaceLifeFrame life = lifeAt ? lifeAt(k) : motion::FaceLifeFrame{};
    animator_.pose(postureAt(k), lifeAt ? &life : nullptr, deformed_);
    renderer_.updateMesh(deformed_);
    renderer_.render(camera_, image_);
    pipeline.push(image_);
  }
  pipeline.finish();
}

void TalkingHead::renderClip(const media::AudioBuffer& audio, const std::string& audioName,
                             const phonetics::Transcription& transcription, const visemes::VisemeModel& model,
                             const fs::path& out, const ClipOptions& o) {
  checkAudioCoversTranscription(audio, audioName, transcription, o);
  motion::TrajectoryOptions to = o.trajectory;
  to.restLipGap_mm = model.restLipGap_mm();
  const auto trajectory = motion::FiducialTrajectory::build(visemes::assignVisemes(transcription, model), to);
  media::VideoFormat format;
  format.width = renderer_.width();
  format.height = renderer_.height();
  format.fps = o.fps;
  media::ClipWriter writer(out, format, audio);
  const int64_t frames = writer.framesExpected();
  if (o.framesDir) fs::create_directories(*o.framesDir);
  // Encoding (and PNG writing) run on the pipeline's thread, overlapping the next frame's rendering.
  auto consume = [&](int64_t k, const render::Image& image) {
    writer.writeFrame(image.rgba, media::RowOrder::TopFirst);
    if (o.framesDir) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(k));
      render::writePng(*o.framesDir / name, image);
    }
    if (o.progress) o.progress(k + 1, frames);
  };
  const auto life = motion::FaceLifeSchedule::build(o.faceLife, o.fps.frameTime_s(frames));
  TalkingHead::LifeAt lifeAt;
  if (o.faceLife.any()) lifeAt = [&](int64_t k) { return life.at(o.fps.frameTime_s(k)); };
  renderFrames([&](int64_t k) { return trajectory.at(o.fps.frameTime_s(k)); }, frames, consume, lifeAt);
  writer.finish();
}

}  // namespace fala::compose
