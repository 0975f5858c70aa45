// Bounded regularised least squares for blendshape weights (docs/arkit.md):
//
//   minimise  |A w − b|² + λ |w − w_prev|² + μ |w|²   subject to  lo ≤ w ≤ hi
//
// A is m × n (m residual rows, n blendshapes), λ the smoothness toward the
// previous frame, μ a small ridge that makes the problem strictly convex when
// A has fewer rows than columns. Solved exactly (to rounding) by a primal
// active-set method on the normal equations: the free variables' Newton step,
// shortened at the first bound it crosses; a bound is released when its
// gradient points inward (Nocedal & Wright 2006, §16.5). n is small (tens).
#pragma once

#include <cstddef>
#include <vector>

namespace fala::face {

struct BoundedLsqProblem {
  size_t rows = 0, cols = 0;
  std::vector<double> a;      ///< row-major, rows × cols
  std::vector<double> b;      ///< rows
  std::vector<double> prior;  ///< cols, w_prev (empty: zeros)
  double smoothness = 0;      ///< λ ≥ 0
  double ridge = 1e-9;        ///< μ ≥ 0; λ + μ > 0 or A of full column rank
  double lower = 0, upper = 1;
};

struct BoundedLsqResult {
  std::vector<double> w;
  double residualNorm = 0;  ///< |A w − b|
  int iterations = 0;
  /// Largest violation of the optimality (KKT) conditions: |g_i| for a free
  /// w_i, the wrong-signed part of g_i at a bound (g the objective's gradient / 2).
  double kktViolation = 0;
};

/// Solves the problem; `start` (empty: the prior clamped to the bounds) warms it.
BoundedLsqResult solveBoundedLsq(const BoundedLsqProblem& problem, const std::vector<double>& start = {});

}  // namespace fala::face
