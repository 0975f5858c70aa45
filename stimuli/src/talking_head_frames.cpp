#include "fala/stimuli/talking_head_frames.h"

#include <algorithm>
#include <array>
#include <optional>

#include "fala/motion/trajectory.h"

namespace fala::stimuli {

phonetics::Transcription shiftedTranscription(const phonetics::Transcription& t, double offset_s) {
  phonetics::Transcription out = t;
  for (phonetics::Phone& p : out.phones) {
    p.start_s += offset_s;
    p.end_s += offset_s;
  }
  for (phonetics::Word& w : out.words) {
    w.start_s += offset_s;
    w.end_s += offset_s;
  }
  return out;
}

media::EncodedVideo renderTalkingHeadVideo(compose::TalkingHead& head,
                                           const phonetics::Transcription& transcription,
                                           const visemes::VisemeModel& model,
                                           const media::VideoFormat& format, int64_t count,
                                           const motion::TrajectoryOptions& trajectoryOptions,
                                           StageTimes* times, const motion::FaceLifeSchedule* life) {
  motion::TrajectoryOptions to = trajectoryOptions;
  to.restLipGap_mm = model.restLipGap_mm();
  const auto trajectory = motion::FiducialTrajectory::build(visemes::assignVisemes(transcription, model), to);
  media::VideoEncoder encoder(format);
  using State = std::array<double, 22>;  // posture and face-life frame, exactly
  std::optional<State> previous;         // of frame k − 1
  const bool living = life && life->options().any();
  head.animator().reset();
  for (int64_t k = 0; k < count; ++k) {
    const double t_s = format.fps.frameTime_s(k);
    const visemes::Posture posture = trajectory.at(t_s);
    const motion::FaceLifeFrame lf = living ? life->at(t_s) : motion::FaceLifeFrame{};
    State flat{};
    const std::array<double, 12> pf = posture.flat();
    std::copy(pf.begin(), pf.end(), flat.begin());
    const double lv[10] = {lf.eyelidClosure,        lf.gazeYaw_rad,
                           lf.gazePitch_rad,        lf.headRotation_rad.x,
                           lf.headRotation_rad.y,   lf.headRotation_rad.z,
                           lf.headTranslation_mm.x, lf.headTranslation_mm.y,
                           lf.headTranslation_mm.z, 0.0};
    std::copy(std::begin(lv), std::end(lv), flat.begin() + 12);
    if (previous == flat) {
      encoder.repeatFrame();
      tally(times, Tally::FramesReused);
      continue;
    }
    render::Image image;
    {
      StageTimer timer(times, Stage::Rendering);
      image = head.renderPosture(posture, living ? &lf : nullptr);
    }
    StageTimer timer(times, Stage::Encoding);
    encoder.writeFrame(image.rgba);
    tally(times, Tally::FramesRendered);
    tally(times, Tally::FramesEncoded);
    previous = flat;
  }
  StageTimer timer(times, Stage::Encoding);
  return encoder.finish();
}

}  // namespace fala::stimuli
