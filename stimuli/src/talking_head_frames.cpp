#include "fala/stimuli/talking_head_frames.h"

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
                                           StageTimes* times) {
  motion::TrajectoryOptions to = trajectoryOptions;
  to.restLipGap_mm = model.restLipGap_mm();
  const auto trajectory = motion::FiducialTrajectory::build(visemes::assignVisemes(transcription, model), to);
  media::VideoEncoder encoder(format);
  std::optional<std::array<double, 12>> previous;  // posture of frame k − 1, exactly
  for (int64_t k = 0; k < count; ++k) {
    const visemes::Posture posture = trajectory.at(format.fps.frameTime_s(k));
    const std::array<double, 12> flat = posture.flat();
    if (previous == flat) {
      encoder.repeatFrame();
      tally(times, Tally::FramesReused);
      continue;
    }
    render::Image image;
    {
      StageTimer timer(times, Stage::Rendering);
      image = head.renderPosture(posture);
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
