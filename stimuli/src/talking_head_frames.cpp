#include "fala/stimuli/talking_head_frames.h"

#include <chrono>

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
  const motion::FiducialTrajectory trajectory =
      compose::speechTrajectory(transcription, model, trajectoryOptions);
  media::VideoEncoder encoder(format);
  const bool living = life && life->options().any();
  // compose's frame loop: rendering here, encoding on the pipeline's thread
  // (its time is summed there and added once the loop is done: StageTimes is
  // one thread's), repeated postures neither rendered nor encoded again.
  double encoding_s = 0;
  auto timed = [&encoding_s](auto&& work) {
    const auto t0 = std::chrono::steady_clock::now();
    work();
    encoding_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  compose::FrameSink sink;
  sink.frame = [&](int64_t, const render::Image& image) { timed([&] { encoder.writeFrame(image.rgba); }); };
  sink.repeat = [&](int64_t) { timed([&] { encoder.repeatFrame(); }); };
  compose::TalkingHead::LifeAt lifeAt;
  if (living) lifeAt = [&](int64_t k) { return life->at(format.fps.frameTime_s(k)); };
  compose::FrameCounts counts;
  {
    StageTimer timer(times, Stage::Rendering);  // the loop's wall time, encoding overlapped
    counts = head.renderFrames([&](int64_t k) { return trajectory.at(format.fps.frameTime_s(k)); }, count,
                               sink, lifeAt);
  }
  if (times) times->add(Stage::Encoding, encoding_s);
  tally(times, Tally::FramesRendered, counts.rendered);
  tally(times, Tally::FramesEncoded, counts.rendered);
  tally(times, Tally::FramesReused, counts.reused);
  StageTimer timer(times, Stage::Encoding);
  return encoder.finish();
}

}  // namespace fala::stimuli
