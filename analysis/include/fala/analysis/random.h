// Portable seeded randomness for the analysis (bootstrap, parametric
// bootstrap, simulated studies): SplitMix64 (Steele, Lea & Flood 2014) and
// samplers with fixed, documented algorithms. <random>'s distributions are not
// used: their algorithms are implementation-defined, so a seed would give other
// numbers with another standard library. (Mirrors experiment's SplitMix64;
// analysis depends only on core.)
#pragma once

#include <cstdint>

namespace fala::analysis {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}

  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Uniform integer in [0, n), n > 0, without modulo bias (rejection sampling).
  uint64_t below(uint64_t n) {
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do x = next();
    while (x >= limit);
    return x % n;
  }

  /// Uniform in [0, 1): the top 53 bits of one output, exactly k · 2⁻⁵³.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1p-53; }

  /// Uniform in (0, 1): (k + ½) · 2⁻⁵³, never 0 or 1 (for inversion).
  double openUniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1p-53; }

 private:
  uint64_t state_;
};

/// Standard normal deviate by inversion of one open uniform (Wichura 1988, AS 241, PPND16:
/// relative error about 1e-16).
double standardNormal(SplitMix64& rng);

/// The standard normal quantile Φ⁻¹(p), 0 < p < 1 (Wichura 1988, AS 241).
double normalQuantile(double p);

/// Binomial(n, p) count as the sum of n Bernoulli draws `uniform() < p` (exact for any n, p; O(n)).
int binomial(SplitMix64& rng, int n, double p);

}  // namespace fala::analysis
