// The paper's masker: white noise with a uniform distribution on [−A, A] (§VI),
// from a seeded, portable generator. docs/stimuli.md gives the algorithm in
// enough detail to regenerate the exact samples elsewhere (MATLAB, numpy).
#pragma once

#include <cstdint>
#include <vector>

namespace fala::stimuli {

/// SplitMix64's output function (Steele, Lea & Flood 2014): a bijective
/// 64-bit mix, used to derive independent seeds.
uint64_t splitMix64(uint64_t x);

/// The seed of the noise of one item × SNR (0-based indices in the protocol):
///   s1 = splitMix64(studySeed); s2 = splitMix64(s1 ^ (itemIndex + 1));
///   seed = splitMix64(s2 ^ ((snrIndex + 1) << 32))
uint64_t noiseSeed(uint64_t studySeed, uint64_t itemIndex, uint64_t snrIndex);

/// Maps one 64-bit draw to (−1, 1): with k = x >> 11 (the top 53 bits),
/// v = (2k + 1 − 2^53) · 2^−53, the centre of cell k of 2^53 equal cells.
/// Exact in IEEE double; symmetric about 0; never 0 or ±1.
double uniformFromBits(uint64_t x);

/// `count` samples of uniform white noise on (−1, 1) (unit amplitude A = 1):
/// std::mt19937_64 seeded with `seed` (its sequence is fixed by the C++
/// standard, unlike the distributions), each output through uniformFromBits().
std::vector<double> uniformWhiteNoise(int64_t count, uint64_t seed);

/// Raised-cosine fade-in over the first `rampSamples` and fade-out over the
/// last: w[n] = 0.5 − 0.5·cos(π (n + 0.5) / R) for n < R, mirrored at the end, 1
/// elsewhere. Multiplied into the noise only, never into the speech.
std::vector<double> raisedCosineEnvelope(int64_t count, int64_t rampSamples);

}  // namespace fala::stimuli
