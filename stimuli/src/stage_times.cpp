#include "fala/stimuli/stage_times.h"

namespace fala::stimuli {

const char* stageName(Stage stage) {
  switch (stage) {
    case Stage::Speech:
      return "speech";
    case Stage::Mixing:
      return "mixing";
    case Stage::Masters:
      return "masters";
    case Stage::Heads:
      return "heads";
    case Stage::Rendering:
      return "rendering";
    case Stage::Encoding:
      return "encoding";
    case Stage::Muxing:
      return "muxing";
    case Stage::Hashing:
      return "hashing";
    case Stage::Manifest:
      return "manifest";
  }
  return "?";
}

const char* tallyName(Tally tally) {
  switch (tally) {
    case Tally::FramesRendered:
      return "frames_rendered";
    case Tally::FramesEncoded:
      return "frames_encoded";
    case Tally::FramesReused:
      return "frames_reused";
    case Tally::Clips:
      return "clips";
    case Tally::ClipBytes:
      return "clip_bytes";
  }
  return "?";
}

void StageTimes::add(const StageTimes& other) {
  for (size_t k = 0; k < kStageCount; ++k) s_[k] += other.s_[k];
  for (size_t k = 0; k < kTallyCount; ++k) n_[k] += other.n_[k];
}

double StageTimes::total_s() const {
  double t = 0;
  for (double s : s_) t += s;
  return t;
}

}  // namespace fala::stimuli
