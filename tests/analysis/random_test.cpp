// The analysis's portable generator and samplers (fala/analysis/random.h).
#include "fala/analysis/random.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace fala::analysis {
namespace {

TEST(AnalysisRandom, SplitMix64MatchesTheReferenceOutputs) {
  // The reference sequence for seed 1234567 (Vigna's splitmix64.c; Rosetta Code,
  // "Pseudo-random numbers/Splitmix64").
  SplitMix64 rng(1234567);
  for (uint64_t expected : {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                            4593380528125082431ull, 16408922859458223821ull})
    EXPECT_EQ(rng.next(), expected);
}

TEST(AnalysisRandom, UniformsAreDyadicAndInRange) {
  SplitMix64 a(9), b(9);
  for (int i = 0; i < 10000; ++i) {
    const uint64_t bits = a.next() >> 11;
    const double u = b.uniform();
    EXPECT_EQ(u, std::ldexp(static_cast<double>(bits), -53));
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
  SplitMix64 c(10);
  for (int i = 0; i < 10000; ++i) {
    const double u = c.openUniform();
    EXPECT_GT(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(AnalysisRandom, BelowIsUniformWithoutBias) {
  // 7 bins, 70,000 draws: each bin within 5 binomial SDs of 10,000.
  SplitMix64 rng(3);
  std::vector<int> bins(7, 0);
  for (int i = 0; i < 70000; ++i) ++bins[rng.below(7)];
  const double sd = std::sqrt(70000 * (1.0 / 7) * (6.0 / 7));
  for (int b : bins) EXPECT_NEAR(b, 10000, 5 * sd);
}

TEST(AnalysisRandom, NormalQuantileInvertsTheNormalCdf) {
  // Φ(x) = erfc(−x/√2)/2; AS 241 is accurate to about 1e-16 relative, so Φ(Φ⁻¹(p)) = p to
  // within the conditioning of Φ (a few ulps of p in the centre, |x|·ulp(x)·φ(x)/Φ in the tails).
  for (double p : {1e-300, 1e-100, 1e-20, 1e-10, 1e-5, 0.001, 0.01, 0.025, 0.1, 0.3, 0.5, 0.6, 0.9, 0.975,
                   0.999, 1 - 1e-10}) {
    const double x = normalQuantile(p);
    const double back = 0.5 * std::erfc(-x / std::sqrt(2.0));
    const double tol = 1e-13 * std::max(1.0, std::fabs(x) * std::fabs(x));
    EXPECT_NEAR(back / p, 1.0, tol) << p;
  }
  EXPECT_EQ(normalQuantile(0.5), 0.0);
  EXPECT_NEAR(normalQuantile(0.975), 1.959963984540054, 1e-15);  // qnorm(0.975) in R
  EXPECT_DOUBLE_EQ(normalQuantile(0.2), -normalQuantile(0.8));
}

TEST(AnalysisRandom, NormalAndBinomialMoments) {
  // 200,000 normal deviates: mean within 5 SE of 0, variance within 5 SE of 1.
  SplitMix64 rng(11);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = standardNormal(rng);
    sum += z, sum2 += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  // Binomial(30, 0.2), 20,000 draws: mean 6 and variance 4.8 within 5 SE.
  const int draws = 20000;
  double bs = 0, bs2 = 0;
  for (int i = 0; i < draws; ++i) {
    const int k = binomial(rng, 30, 0.2);
    ASSERT_GE(k, 0);
    ASSERT_LE(k, 30);
    bs += k, bs2 += static_cast<double>(k) * k;
  }
  const double mean = bs / draws, var = bs2 / draws - mean * mean;
  EXPECT_NEAR(mean, 6.0, 5 * std::sqrt(4.8 / draws));
  EXPECT_NEAR(var, 4.8, 5 * 4.8 * std::sqrt(2.0 / draws));
  EXPECT_EQ(binomial(rng, 10, 0.0), 0);
  EXPECT_EQ(binomial(rng, 10, 1.0), 10);
}

}  // namespace
}  // namespace fala::analysis
