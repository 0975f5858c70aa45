// The masker is uniform, white and reproducible (§VI: "white random noise with
// uniform distribution"). Tolerances are stated as multiples of the
// statistic's standard deviation for N samples.
#include "fala/stimuli/noise.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <set>

#include <gtest/gtest.h>

namespace fala::stimuli {
namespace {

constexpr int64_t kN = 1 << 16;

// In-place iterative radix-2 FFT (length a power of two).
void fft(std::vector<std::complex<double>>& a) {
  const size_t n = a.size();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2 * std::numbers::pi / static_cast<double>(len);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (size_t i = 0; i < n; i += len) {
      std::complex<double> w(1);
      for (size_t k = 0; k < len / 2; ++k, w *= step) {
        const auto u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

TEST(Fft, MatchesADirectDft) {
  std::vector<std::complex<double>> x(16);
  for (size_t i = 0; i < x.size(); ++i)
    x[i] = std::sin(0.7 * static_cast<double>(i)) + 0.1 * static_cast<double>(i);
  auto y = x;
  fft(y);
  for (size_t k = 0; k < x.size(); ++k) {
    std::complex<double> sum = 0;
    for (size_t n = 0; n < x.size(); ++n)
      sum += x[n] * std::polar(1.0, -2 * std::numbers::pi * static_cast<double>(k * n) / 16.0);
    EXPECT_NEAR(std::abs(sum - y[k]), 0, 1e-9);
  }
}

TEST(Noise, GeneratorIsTheStandardMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64
  // (seed 5489) is 9981545732273789042 — this pins the engine bit for bit.
  const auto noise = uniformWhiteNoise(10000, 5489);
  EXPECT_EQ(noise[9999], uniformFromBits(9981545732273789042ULL));
}

TEST(Noise, SplitMix64ReferenceValue) {
  // First output of SplitMix64 from state 0 (Vigna's splitmix64.c): 0xE220A8397B1DCDAF.
  EXPECT_EQ(splitMix64(0), 0xE220A8397B1DCDAFULL);
}

TEST(Noise, UniformMappingIsSymmetricAndOpen) {
  EXPECT_EQ(uniformFromBits(0), -1.0 + 0x1.0p-53);
  EXPECT_EQ(uniformFromBits(~0ULL), 1.0 - 0x1.0p-53);
  EXPECT_EQ(uniformFromBits(1ULL << 63), 0x1.0p-53);
  EXPECT_EQ(uniformFromBits((1ULL << 63) - 1), -0x1.0p-53);
}

TEST(Noise, MeanAndVarianceOfAUniformDistribution) {
  const auto x = uniformWhiteNoise(kN, 7);
  double mean = 0, power = 0, lo = 1, hi = -1;
  for (double v : x) {
    mean += v;
    power += v * v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  mean /= kN;
  power /= kN;
  // U(−1,1): mean 0 with sd √(1/3)/√N; E[x²] = A²/3 with sd √(1/5 − 1/9)/√N. Allow 5 sd.
  EXPECT_NEAR(mean, 0, 5 * std::sqrt(1.0 / 3 / kN));
  EXPECT_NEAR(power, 1.0 / 3, 5 * std::sqrt((1.0 / 5 - 1.0 / 9) / kN));
  EXPECT_GT(lo, -1);
  EXPECT_LT(hi, 1);
  EXPECT_LT(lo, -0.999);
  EXPECT_GT(hi, 0.999);
}

TEST(Noise, HistogramIsFlat) {
  const auto x = uniformWhiteNoise(kN, 8);
  constexpr int kBins = 16;
  std::vector<int> counts(kBins);
  for (double v : x) counts[std::min(kBins - 1, static_cast<int>((v + 1) / 2 * kBins))]++;
  const double expected = static_cast<double>(kN) / kBins, sd = std::sqrt(expected * (1 - 1.0 / kBins));
  for (int c : counts) EXPECT_NEAR(c, expected, 5 * sd);
}

TEST(Noise, SpectrumIsFlat) {
  // Welch: K blocks of 1024 samples (rectangular window, no overlap), band
  // powers of 32 bins each. Each periodogram bin is σ²·χ²(2)/2; a band averages
  // 32·K independent ones, so its relative sd is 1/√(32·K) = 2.2 % for K = 64:
  // ±5 sd ≈ ±0.45 dB; we allow ±0.5 dB around the mean band power.
  constexpr size_t kBlock = 1024, kBand = 32;
  const auto x = uniformWhiteNoise(kN, 9);
  std::vector<double> psd(kBlock / 2, 0.0);
  const size_t blocks = x.size() / kBlock;
  for (size_t b = 0; b < blocks; ++b) {
    std::vector<std::complex<double>> a(x.begin() + static_cast<long>(b * kBlock),
                                        x.begin() + static_cast<long>((b + 1) * kBlock));
    fft(a);
    for (size_t k = 0; k < kBlock / 2; ++k) psd[k] += std::norm(a[k]) / static_cast<double>(blocks * kBlock);
  }
  std::vector<double> bands;
  for (size_t start = kBand; start + kBand <= psd.size(); start += kBand) {  // skip the band holding DC
    double sum = 0;
    for (size_t k = start; k < start + kBand; ++k) sum += psd[k];
    bands.push_back(sum / kBand);
  }
  double mean = 0;
  for (double b : bands) mean += b / static_cast<double>(bands.size());
  EXPECT_NEAR(mean, 1.0 / 3, 0.02);  // white: the PSD level equals the variance A²/3
  for (double b : bands) EXPECT_NEAR(10 * std::log10(b / mean), 0.0, 0.5);
}

TEST(Noise, AutocorrelationVanishes) {
  const auto x = uniformWhiteNoise(kN, 10);
  double r0 = 0;
  for (double v : x) r0 += v * v;
  for (int lag = 1; lag <= 10; ++lag) {
    double r = 0;
    for (size_t n = static_cast<size_t>(lag); n < x.size(); ++n) r += x[n] * x[n - static_cast<size_t>(lag)];
    EXPECT_NEAR(r / r0, 0.0, 5 / std::sqrt(static_cast<double>(kN))) << "lag " << lag;  // sd of r_k ≈ 1/√N
  }
}

TEST(Noise, SameSeedSameNoiseDifferentSeedsDiffer) {
  EXPECT_EQ(uniformWhiteNoise(1000, 123), uniformWhiteNoise(1000, 123));
  std::set<uint64_t> seeds;
  for (uint64_t item = 0; item < 27; ++item)
    for (uint64_t snr = 0; snr < 5; ++snr) seeds.insert(noiseSeed(2024, item, snr));
  EXPECT_EQ(seeds.size(), 27u * 5u);
  EXPECT_NE(noiseSeed(2024, 0, 1), noiseSeed(2024, 1, 0));
  EXPECT_NE(noiseSeed(2024, 0, 0), noiseSeed(2025, 0, 0));
  EXPECT_EQ(noiseSeed(2024, 3, 2), noiseSeed(2024, 3, 2));
  const auto a = uniformWhiteNoise(1000, noiseSeed(1, 0, 0)), b = uniformWhiteNoise(1000, noiseSeed(1, 0, 1));
  double dot = 0;
  for (size_t n = 0; n < a.size(); ++n) dot += a[n] * b[n];
  EXPECT_LT(std::fabs(dot / 1000 / (1.0 / 3)), 5 / std::sqrt(1000.0));  // uncorrelated
}

TEST(Noise, RaisedCosineEnvelope) {
  const auto w = raisedCosineEnvelope(1000, 100);
  EXPECT_NEAR(w[0], 0.5 - 0.5 * std::cos(std::numbers::pi * 0.5 / 100), 1e-15);
  EXPECT_NEAR(w[999], w[0], 1e-15);
  EXPECT_NEAR(w[49] + w[50], 1.0, 1e-12);  // odd symmetry about the ramp's midpoint
  for (size_t n = 100; n < 900; ++n) EXPECT_EQ(w[n], 1.0);
  for (size_t n = 1; n < 100; ++n) EXPECT_GT(w[n], w[n - 1]);
}

}  // namespace
}  // namespace fala::stimuli
