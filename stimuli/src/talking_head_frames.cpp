#include "fala/stimuli/talking_head_frames.h"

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

std::vector<std::vector<uint8_t>> renderTalkingHeadFrames(compose::TalkingHead& head,
                                                          const phonetics::Transcription& transcription,
                                                          const visemes::VisemeModel& model,
                                                          media::FrameRate fps, int64_t count) {
  const auto trajectory = motion::FiducialTrajectory::build(visemes::assignVisemes(transcription, model));
  std::vector<std::vector<uint8_t>> frames;
  frames.reserve(static_cast<size_t>(count));
  for (int64_t k = 0; k < count; ++k)
    frames.push_back(head.renderPosture(trajectory.at(fps.frameTime_s(k))).rgba);
  return frames;
}

}  // namespace fala::stimuli
