#include "fala/compose/talking_head.h"

#include <array>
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

motion::FiducialTrajectory speechTrajectory(const phonetics::Transcription& transcription,
                                            const visemes::VisemeModel& model,
                                            motion::TrajectoryOptions options) {
  options.restLipGap_mm = model.restLipGap_mm();
  return motion::FiducialTrajectory::build(visemes::assignVisemes(transcription, model), options);
}

TalkingHead::TalkingHead(Head head, FrameSize size, face::RigOptions rigOptions, int samples)
    : head_(std::move(head)),
      animator_([&] {
        if (rigOptions.sourceName.empty()) rigOptions.sourceName = head_.name;
        return face::HeadAnimator(head_.mesh, head_.landmarks, rigOptions);
      }()),
      renderer_([&] {
        render::OffscreenOptions o;
        o.width = size.width, o.height = size.height, o.samples = samples;
        return o;
      }()) {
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

FrameCounts TalkingHead::renderFrames(const PostureAt& postureAt, int64_t count, const FrameSink& sink,
                                      const LifeAt& lifeAt) {
  FramePipeline pipeline(sink.frame, 2, sink.repeat);
  FrameCounts counts;
  animator_.reset();
  // A frame repeats the previous one when everything it shows is the same:
  // the posture (lips, jaw, tongue) and the face-life state. Never for an
  // ARKit head: its solve leans on the previous frame's weights.
  const bool mayRepeat = sink.repeat && !animator_.isArkit();
  std::optional<std::vector<double>> previous;  // the state of frame k − 1, exactly
  for (int64_t k = 0; k < count; ++k) {
    const visemes::Posture posture = postureAt(k);
    const motion::FaceLifeFrame life = lifeAt ? lifeAt(k) : motion::FaceLifeFrame{};
    const std::array<double, 12> flat = posture.flat();
    std::vector<double> state(flat.begin(), flat.end());
    state.insert(state.end(), posture.tongue.begin(), posture.tongue.end());
    state.insert(state.end(),
                 {life.eyelidClosure, life.gazeYaw_rad, life.gazePitch_rad, life.headRotation_rad.x,
                  life.headRotation_rad.y, life.headRotation_rad.z, life.headTranslation_mm.x,
                  life.headTranslation_mm.y, life.headTranslation_mm.z});
    if (mayRepeat && previous == state) {
      pipeline.pushRepeat();
      ++counts.reused;
      continue;
    }
    animator_.pose(posture, lifeAt ? &life : nullptr, deformed_);
    renderer_.updateMesh(deformed_);
    renderer_.render(camera_, image_);
    pipeline.push(image_);
    ++counts.rendered;
    previous = std::move(state);
  }
  pipeline.finish();
  return counts;
}

void TalkingHead::renderClip(const media::AudioBuffer& audio, const std::string& audioName,
                             const phonetics::Transcription& transcription, const visemes::VisemeModel& model,
                             const fs::path& out, const ClipOptions& o) {
  checkAudioCoversTranscription(audio, audioName, transcription, o);
  const motion::FiducialTrajectory trajectory = speechTrajectory(transcription, model, o.trajectory);
  media::VideoFormat format;
  format.width = renderer_.width();
  format.height = renderer_.height();
  format.fps = o.fps;
  media::ClipWriter writer(out, format, audio);
  const int64_t frames = writer.framesExpected();
  if (o.framesDir) fs::create_directories(*o.framesDir);
  auto pngName = [&](int64_t k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(k));
    return *o.framesDir / name;
  };
  // Encoding (and PNG writing) run on the pipeline's thread, overlapping the next frame's rendering.
  FrameSink sink;
  sink.frame = [&](int64_t k, const render::Image& image) {
    writer.writeFrame(image.rgba, media::RowOrder::TopFirst);
    if (o.framesDir) render::writePng(pngName(k), image);
    if (o.progress) o.progress(k + 1, frames);
  };
  sink.repeat = [&](int64_t k) {
    writer.repeatFrame();  // the previous frame's packet again: the same pixels
    if (o.framesDir) {     // a copy of the previous PNG, under a temporary name until complete
      const fs::path to = pngName(k), partial = to.string() + ".partial";
      fs::copy_file(pngName(k - 1), partial, fs::copy_options::overwrite_existing);
      fs::rename(partial, to);
    }
    if (o.progress) o.progress(k + 1, frames);
  };
  const auto life = motion::FaceLifeSchedule::build(o.faceLife, o.fps.frameTime_s(frames));
  TalkingHead::LifeAt lifeAt;
  if (o.faceLife.any()) lifeAt = [&](int64_t k) { return life.at(o.fps.frameTime_s(k)); };
  counts_ =
      renderFrames([&](int64_t k) { return trajectory.at(o.fps.frameTime_s(k)); }, frames, sink, lifeAt);
  writer.finish();
}

}  // namespace fala::compose
