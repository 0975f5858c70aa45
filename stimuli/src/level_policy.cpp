// The set's global gain (level_policy.h, docs/stimuli.md "Levels").
#include "fala/stimuli/level_policy.h"

#include <algorithm>
#include <cmath>

namespace fala::stimuli {

double quantisationMargin(MasterEncoding encoding) {
  return encoding == MasterEncoding::Pcm24 ? 0x1.0p-23 : 0x1.0p-24;
}

double globalGainFor(double setPeakAtUnitGain, const LevelSettings& levels) {
  const double limit = std::pow(10.0, levels.peakLimit_dbfs / 20.0) - quantisationMargin(levels.master);
  if (!(setPeakAtUnitGain > limit)) return 1.0;
  return limit / setPeakAtUnitGain;
}

SetGain computeSetGain(std::span<const MixInput> inputs, const LevelSettings& levels) {
  SetGain out;
  for (const MixInput& input : inputs) {
    const Mix mix = mixAtSnr(input, 1.0);
    double peak = 0;
    for (double v : mix.samples) peak = std::max(peak, std::fabs(v));
    out.setPeakAtUnitGain = std::max(out.setPeakAtUnitGain, peak);
  }
  out.globalGain = globalGainFor(out.setPeakAtUnitGain, levels);
  return out;
}

}  // namespace fala::stimuli
