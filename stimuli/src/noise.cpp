// Seeded uniform white noise (§VI) — see docs/stimuli.md "Noise" for the
// bit-exact recipe.
#include "fala/stimuli/noise.h"

#include <cmath>
#include <numbers>
#include <random>

namespace fala::stimuli {

uint64_t splitMix64(uint64_t x) {
  // Constants of SplitMix64 (Steele, Lea & Flood 2014; Vigna's reference C).
  uint64_t z = x + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

uint64_t noiseSeed(uint64_t studySeed, uint64_t itemIndex, uint64_t snrIndex) {
  const uint64_t s1 = splitMix64(studySeed);
  const uint64_t s2 = splitMix64(s1 ^ (itemIndex + 1));
  return splitMix64(s2 ^ ((snrIndex + 1) << 32));
}

double uniformFromBits(uint64_t x) {
  // k = the top 53 bits; v = (2k + 1 − 2^53) / 2^53, the centre of cell k of
  // 2^53 equal cells on (−1, 1). The odd integer 2k + 1 − 2^53 has |·| < 2^53,
  // so the int64 → double conversion and the power-of-two scaling are exact.
  const auto k = static_cast<int64_t>(x >> 11);
  const int64_t odd = 2 * k + 1 - (int64_t{1} << 53);
  return static_cast<double>(odd) * 0x1.0p-53;
}

std::vector<double> uniformWhiteNoise(int64_t count, uint64_t seed) {
  // std::mt19937_64 is specified bit for bit by [rand.predef]; the standard
  // distributions are not, so the mapping to (−1, 1) is ours.
  std::mt19937_64 engine(seed);
  std::vector<double> out(static_cast<size_t>(std::max<int64_t>(count, 0)));
  for (double& v : out) v = uniformFromBits(engine());
  return out;
}

std::vector<double> raisedCosineEnvelope(int64_t count, int64_t rampSamples) {
  std::vector<double> w(static_cast<size_t>(std::max<int64_t>(count, 0)), 1.0);
  const int64_t ramp = std::min(rampSamples, count / 2);
  for (int64_t n = 0; n < ramp; ++n) {
    const double g =
        0.5 - 0.5 * std::cos(std::numbers::pi * (static_cast<double>(n) + 0.5) / static_cast<double>(ramp));
    w[static_cast<size_t>(n)] = g;
    w[static_cast<size_t>(count - 1 - n)] = g;
  }
  return w;
}

}  // namespace fala::stimuli
