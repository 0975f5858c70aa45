// The talking head end to end (paper Fig. 1): a head and its rig, an offscreen
// renderer and a frontal camera, turning a timed transcription into frames and
// a clip composed with its audio.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "fala/compose/frame_pipeline.h"
#include "fala/face/face_rig.h"
#include "fala/face/head_animator.h"
#include "fala/face/mesh.h"
#include "fala/media/audio.h"
#include "fala/media/clip.h"
#include "fala/motion/face_life.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/phone.h"
#include "fala/render/camera.h"
#include "fala/render/image.h"
#include "fala/render/offscreen_renderer.h"
#include "fala/visemes/viseme.h"

namespace fala::compose {

/// A head ready to be rigged.
struct Head {
  face::HeadMesh mesh;
  face::Landmarks landmarks;
  std::string name;  ///< "default head" or the file it came from
};

/// The built-in head for "" or "default", else a glTF head file with its
/// landmarks (sidecar or extras; `landmarks` overrides). A `landmarks` file
/// with the default head is an InputError: that head has its own.
Head loadHead(const std::string& pathOrDefault,
              const std::optional<std::filesystem::path>& landmarks = std::nullopt);

struct FrameSize {
  int width = 640;
  int height = 480;
};

/// "640x480" → {640, 480}; InputError naming `option` otherwise.
FrameSize parseSize(const std::string& text, const std::string& option = "--size");

/// Called after each frame with (frames done, frames total).
using Progress = std::function<void(int64_t, int64_t)>;

struct ClipOptions {
  media::FrameRate fps{30, 1};
  std::optional<std::filesystem::path> framesDir;  ///< also write frame_000000.png …
  /// How much longer than the transcription the audio may be (seconds) before
  /// it is refused as probably not the same utterance.
  double maxAudioExcess_s = 2.0;
  /// How much shorter than the transcription the audio may be (rounding of
  /// segmentation tools), seconds.
  double audioShortTolerance_s = 0.010;
  Progress progress;
  /// How the trajectories are timed (motion::Timing); the model's rest lip gap is filled in.
  motion::TrajectoryOptions trajectory;
  /// Blinks, gaze shifts and head micro-motion (docs/face-life.md); all off by default.
  motion::FaceLifeOptions faceLife;
};

/// Where TalkingHead::renderFrames sends the frames: called on the pipeline's
/// second thread (FramePipeline), in order, each frame exactly once.
struct FrameSink {
  FramePipeline::Consumer frame;         ///< frame k, new pixels (row 0 at the top)
  FramePipeline::RepeatConsumer repeat;  ///< frame k shows exactly frame k − 1's pixels
};

/// What renderFrames did: frames rendered, and frames that repeated the previous one.
struct FrameCounts {
  int64_t rendered = 0;
  int64_t reused = 0;
};

class TalkingHead {
 public:
  /// Rigs the head (an ArkitRig when it carries the 52 ARKit blendshapes,
  /// docs/arkit.md; the FaceRig otherwise) and creates the offscreen renderer
  /// (EGL). `samples` > 1 renders with that many MSAA samples
  /// (render::OffscreenOptions::samples; off by default, docs/render.md
  /// "Anti-aliasing"). Throws InputError for a head the rig cannot use,
  /// SystemError without GL.
  TalkingHead(Head head, FrameSize size, face::RigOptions rigOptions = {}, int samples = 0);

  /// Back-face culling (render::HeadRenderer::setCullBackFaces). On for the
  /// default head, whose surfaces are closed and wound consistently (the test
  /// DefaultHeadCulling checks that the frames are unchanged): on llvmpipe it
  /// skips rasterising the back of the head. Off for foreign heads, which may
  /// have mixed winding.
  void setCullBackFaces(bool cull) { renderer_.renderer().setCullBackFaces(cull); }

  /// Frames the head by a preset (render::framePreset); full face by default.
  void setCameraPreset(render::CameraPreset preset);

  /// One frame of the head in a posture (mm from rest).
  /// `life` (may be null): eyelids, gaze and head motion of that instant.
  render::Image renderPosture(const visemes::Posture& posture, const motion::FaceLifeFrame* life = nullptr);

  /// The posture of frame k (mm from rest).
  using PostureAt = std::function<visemes::Posture(int64_t k)>;
  /// The face-life state of frame k.
  using LifeAt = std::function<motion::FaceLifeFrame(int64_t k)>;

  /// The one frame loop of fala (`fala render` and the stimulus builder):
  /// renders frames 0 … count − 1 in the postures `postureAt` gives (and the
  /// face-life states `lifeAt` gives, when set) and hands each to `sink` on a
  /// second thread (FramePipeline), in order, while the next one renders. A
  /// frame whose posture and face-life state equal the previous frame's
  /// exactly (the rest before and after speech, held targets) is not rendered
  /// again: it goes to `sink.repeat`, the renderer being a function of them
  /// (tests Determinism.*, TalkingHeadVideo.DecodesToTheFramesRenderedOneByOne);
  /// never for an ARKit head. Rethrows the sink's exceptions here.
  FrameCounts renderFrames(const PostureAt& postureAt, int64_t count, const FrameSink& sink,
                           const LifeAt& lifeAt = {});

  /// Renders and encodes a clip: frame k at k / fps shows the trajectory's
  /// posture at that instant of the audio clock; the audio is copied
  /// bit-identically. Checks that audio and transcription agree in length.
  /// Atomic: on any error no clip (nor partial frame folder file) is left.
  void renderClip(const media::AudioBuffer& audio, const std::string& audioName,
                  const phonetics::Transcription& transcription, const visemes::VisemeModel& model,
                  const std::filesystem::path& out, const ClipOptions& options = {});
  /// What the last renderClip did.
  const FrameCounts& lastCounts() const { return counts_; }

  const Head& head() const { return head_; }
  /// The FaceRig (of the ArkitRig too: its fiducial targets and TMJ).
  const face::FaceRig& rig() const { return animator_.faceRig(); }
  face::HeadAnimator& animator() { return animator_; }
  const face::HeadAnimator& animator() const { return animator_; }
  const render::Camera& camera() const { return camera_; }
  /// Replaces the clip camera (the Fig. 13 frontal framing by default).
  void setCamera(const render::Camera& camera) { camera_ = camera; }
  render::OffscreenRenderer& renderer() { return renderer_; }

 private:
  Head head_;
  face::HeadAnimator animator_;
  render::OffscreenRenderer renderer_;
  render::Camera camera_;
  face::HeadMesh deformed_;
  render::Image image_;
  FrameCounts counts_;
};

/// The fiducial trajectory of a transcription under a viseme model (the
/// model's rest lip gap filled into `options`): what both `fala render` and
/// the stimulus builder animate.
motion::FiducialTrajectory speechTrajectory(const phonetics::Transcription& transcription,
                                            const visemes::VisemeModel& model,
                                            motion::TrajectoryOptions options = {});

/// Refuses audio that does not fit the transcription (InputError naming both files).
void checkAudioCoversTranscription(const media::AudioBuffer& audio, const std::string& audioName,
                                   const phonetics::Transcription& transcription, const ClipOptions& options);

}  // namespace fala::compose
