// Refining the boundaries DTW carried onto a take (docs/recordings.md "Refinement").
#pragma once

#include <span>
#include <vector>

#include "fala/recordings/align_dtw.h"

namespace fala::recordings {

/// Moves `boundaries` (seconds on the take's clock, ascending; the first is
/// the speech onset, the last its end) as docs/recordings.md says.
void refineBoundaries(std::vector<double>& boundaries, std::span<const double> take, int takeRate,
                      double speechStart_s, double speechEnd_s, const AlignOptions& options);

}  // namespace fala::recordings
