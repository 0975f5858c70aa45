// Refinement of the outer boundaries (align_refine.h, docs/recordings.md "Refinement").
#include "fala/recordings/align_refine.h"

#include <algorithm>

namespace fala::recordings {

void refineBoundaries(std::vector<double>& boundaries, std::span<const double> take, int takeRate,
                      double speechStart_s, double speechEnd_s, const AlignOptions& o) {
  if (boundaries.size() < 2) return;
  // The energy detector's onset and offset are frames of 10 ms whose mean
  // level crosses the threshold: the crossing lies inside the frame, at its
  // centre on average. They replace DTW's first and last boundary when these
  // are within refineReach_s (beyond, the detector saw something else: a
  // breath, a click, and DTW is kept).
  const double onset_s = speechStart_s + 0.5 * o.onsetFrame_s;
  const double offset_s = speechEnd_s - 0.5 * o.onsetFrame_s;
  const double takeEnd_s = static_cast<double>(take.size()) / takeRate;
  if (std::abs(boundaries.front() - onset_s) <= o.refineReach_s && onset_s < boundaries[1])
    boundaries.front() = std::max(0.0, onset_s);
  if (std::abs(boundaries.back() - offset_s) <= o.refineReach_s &&
      offset_s > boundaries[boundaries.size() - 2])
    boundaries.back() = std::min(takeEnd_s, offset_s);
}

}  // namespace fala::recordings
