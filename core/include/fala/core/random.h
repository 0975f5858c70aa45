// Portable seeded randomness: SplitMix64 (Steele, Lea & Flood 2014), with
// uniform draws whose algorithms are fixed here. <random>'s distributions are
// not used anywhere a seed must reproduce a result (schedules, noise-free
// simulations, bootstraps): their algorithms are implementation-defined, so a
// seed would give other numbers with another standard library.
#pragma once

#include <cstdint>

namespace fala {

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

}  // namespace fala
