// The face-life options of an item (protocol.h, docs/face-life.md). Apart from
// protocol.cpp so that the protocol reader does not need the noise code.
#include "fala/stimuli/noise.h"
#include "fala/stimuli/protocol.h"

namespace fala::stimuli {

motion::FaceLifeOptions faceLifeOptions(const Protocol& p, size_t itemIndex) {
  motion::FaceLifeOptions o;
  o.blinks = p.face.blinks;
  o.gaze = p.face.gaze;
  o.headMotion = p.face.headMotion;
  o.blinkRate_per_min = p.face.blinkRate_per_min;
  o.seed = splitMix64(splitMix64(p.study.seed) ^ 0x66616365ull ^ (itemIndex + 1));
  return o;
}

}  // namespace fala::stimuli
