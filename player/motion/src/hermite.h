// Eq. 1 of the paper for one coordinate: the cubic Hermite between targets L
// and R with zero slope at both ends, on normalised time s ∈ [0, 1].
#pragma once

namespace fala::motion::detail {

/// Blend weight of R: −2s³ + 3s² (the weight of L is its complement).
inline double hermiteWeight(double s) {
  return s * s * (3.0 - 2.0 * s);
}

/// d(weight)/ds = 6s(1 − s).
inline double hermiteWeightSlope(double s) {
  return 6.0 * s * (1.0 - s);
}

}  // namespace fala::motion::detail
