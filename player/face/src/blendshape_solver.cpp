// Primal active-set solution of the box-constrained quadratic of
// blendshape_solver.h: with H = AᵀA + (λ + μ) I and c = Aᵀb + λ w_prev, the
// objective is wᵀHw − 2cᵀw + const, its gradient 2 (Hw − c).
#include "fala/face/blendshape_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fala::face {
namespace {

// Solves the SPD system M x = r in place (r becomes x) by Cholesky; M is k × k
// row-major and is overwritten. Returns false when M is not positive definite.
bool choleskySolve(std::vector<double>& m, std::vector<double>& r, size_t k) {
  for (size_t j = 0; j < k; ++j) {
    double d = m[j * k + j];
    for (size_t p = 0; p < j; ++p) d -= m[j * k + p] * m[j * k + p];
    if (!(d > 0)) return false;
    d = std::sqrt(d);
    m[j * k + j] = d;
    for (size_t i = j + 1; i < k; ++i) {
      double s = m[i * k + j];
      for (size_t p = 0; p < j; ++p) s -= m[i * k + p] * m[j * k + p];
      m[i * k + j] = s / d;
    }
  }
  for (size_t i = 0; i < k; ++i) {  // L y = r
    double s = r[i];
    for (size_t p = 0; p < i; ++p) s -= m[i * k + p] * r[p];
    r[i] = s / m[i * k + i];
  }
  for (size_t i = k; i-- > 0;) {  // Lᵀ x = y
    double s = r[i];
    for (size_t p = i + 1; p < k; ++p) s -= m[p * k + i] * r[p];
    r[i] = s / m[i * k + i];
  }
  return true;
}

}  // namespace

BoundedLsqResult solveBoundedLsq(const BoundedLsqProblem& pr, const std::vector<double>& start) {
  const size_t n = pr.cols, m = pr.rows;
  if (pr.a.size() != m * n || pr.b.size() != m || (!pr.prior.empty() && pr.prior.size() != n) ||
      !(pr.lower <= pr.upper) || pr.smoothness < 0 || pr.ridge < 0)
    throw std::invalid_argument("solveBoundedLsq: inconsistent problem dimensions or parameters");
  std::vector<double> h(n * n, 0.0), c(n, 0.0);
  for (size_t r = 0; r < m; ++r) {
    const double* row = &pr.a[r * n];
    for (size_t i = 0; i < n; ++i) {
      if (row[i] == 0) continue;
      c[i] += row[i] * pr.b[r];
      for (size_t j = 0; j < n; ++j) h[i * n + j] += row[i] * row[j];
    }
  }
  for (size_t i = 0; i < n; ++i) {
    h[i * n + i] += pr.smoothness + pr.ridge;
    if (!pr.prior.empty()) c[i] += pr.smoothness * pr.prior[i];
  }
  auto clamp = [&](double v) { return std::clamp(v, pr.lower, pr.upper); };
  BoundedLsqResult res;
  res.w.resize(n);
  for (size_t i = 0; i < n; ++i)
    res.w[i] = clamp(!start.empty() ? start[i] : (pr.prior.empty() ? 0.0 : pr.prior[i]));

  std::vector<double> g(n);
  auto gradient = [&] {
    for (size_t i = 0; i < n; ++i) {
      double s = -c[i];
      for (size_t j = 0; j < n; ++j) s += h[i * n + j] * res.w[j];
      g[i] = s;
    }
  };
  std::vector<size_t> freeSet;
  // Variables at a bound whose gradient points inward but whose coupled Newton
  // step points outward (a zero-length step): held at the bound until a step
  // makes progress, so the method cannot stall.
  std::vector<bool> held(n, false);
  std::vector<double> sub, step;
  const int maxIterations = static_cast<int>(10 * n + 50);
  for (res.iterations = 0; res.iterations < maxIterations; ++res.iterations) {
    gradient();
    // A variable stays at its bound while the gradient pushes it outward.
    freeSet.clear();
    for (size_t i = 0; i < n; ++i) {
      const bool atLower = res.w[i] <= pr.lower && g[i] >= 0;
      const bool atUpper = res.w[i] >= pr.upper && g[i] <= 0;
      if (!atLower && !atUpper && !held[i]) freeSet.push_back(i);
    }
    if (freeSet.empty()) break;
    const size_t k = freeSet.size();
    sub.assign(k * k, 0.0);
    step.assign(k, 0.0);
    for (size_t a = 0; a < k; ++a) {
      step[a] = -g[freeSet[a]];
      for (size_t b = 0; b < k; ++b) sub[a * k + b] = h[freeSet[a] * n + freeSet[b]];
    }
    if (!choleskySolve(sub, step, k))
      throw std::invalid_argument("solveBoundedLsq: the problem is not strictly convex (raise the ridge)");
    double alpha = 1.0;
    size_t blocking = n;
    double blockingBound = 0;
    for (size_t a = 0; a < k; ++a) {
      const double w = res.w[freeSet[a]], d = step[a];
      const double limit = d > 0 ? (pr.upper - w) / d : d < 0 ? (pr.lower - w) / d : 1.0;
      if (limit < alpha) {
        alpha = std::max(0.0, limit);
        blocking = freeSet[a];
        blockingBound = d > 0 ? pr.upper : pr.lower;
      }
    }
    double moved = 0;
    for (size_t a = 0; a < k; ++a) {
      res.w[freeSet[a]] = clamp(res.w[freeSet[a]] + alpha * step[a]);
      moved = std::max(moved, std::abs(alpha * step[a]));
    }
    if (blocking < n) res.w[blocking] = blockingBound;  // exactly on the bound it reached
    if (alpha > 0)
      std::fill(held.begin(), held.end(), false);
    else if (blocking < n)
      held[blocking] = true;
    if (alpha >= 1.0 && moved < 1e-15) break;  // Newton point reached with no change: optimal
    if (alpha >= 1.0) {
      // Check optimality at the new point before another factorisation.
      gradient();
      bool optimal = true;
      for (size_t i = 0; i < n && optimal; ++i) {
        const bool lowOk = res.w[i] <= pr.lower && g[i] >= 0, highOk = res.w[i] >= pr.upper && g[i] <= 0;
        if (!lowOk && !highOk && std::abs(g[i]) > 1e-12 * (1.0 + std::abs(c[i]))) optimal = false;
      }
      if (optimal) break;
    }
  }
  gradient();
  res.kktViolation = 0;
  for (size_t i = 0; i < n; ++i) {
    double v = std::abs(g[i]);
    if (res.w[i] <= pr.lower) v = std::max(0.0, -g[i]);
    if (res.w[i] >= pr.upper) v = std::max(0.0, g[i]);
    res.kktViolation = std::max(res.kktViolation, v);
  }
  double rr = 0;
  for (size_t r = 0; r < m; ++r) {
    double s = -pr.b[r];
    for (size_t j = 0; j < n; ++j) s += pr.a[r * n + j] * res.w[j];
    rr += s * s;
  }
  res.residualNorm = std::sqrt(rr);
  return res;
}

}  // namespace fala::face
