// One global gain for a whole stimulus set (never per-file normalisation):
// every mix is first computed at unit gain, the set's largest |sample| found,
// and G chosen so that no sample of any file exceeds the peak limit
// (−1 dBFS by default). Scaling speech and noise by the same G keeps every SNR.
#pragma once

#include <span>

#include "fala/stimuli/protocol.h"
#include "fala/stimuli/snr_mixer.h"

namespace fala::stimuli {

/// One quantisation step of the master near full scale, as a margin so that
/// rounding can never carry a sample over the limit: 2^−23 for pcm24, 2^−24
/// (float32's half-ulp just below 1) for float32.
double quantisationMargin(MasterEncoding encoding);

/// G = min(1, (10^(limit/20) − margin) / peak): the protocol's levels are kept
/// when they fit under the limit, and lowered together when they do not.
double globalGainFor(double setPeakAtUnitGain, const LevelSettings& levels);

struct SetGain {
  double globalGain = 1;
  double setPeakAtUnitGain = 0;  ///< linear, before G
};

/// Pass one over the set: every mix at unit gain, its peak, and G.
SetGain computeSetGain(std::span<const MixInput> inputs, const LevelSettings& levels);

}  // namespace fala::stimuli
