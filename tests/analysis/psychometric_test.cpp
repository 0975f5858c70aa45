// The speech reception threshold of a psychometric fit and the sign of the visual benefit.
#include "fala/analysis/psychometric.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "fala/analysis/design.h"
#include "fala/analysis/random.h"
#include "fala/analysis/trials.h"

namespace fala::analysis {
namespace {

TEST(AnalysisPsychometric, SrtIsWherePsiEqualsTheLevel) {
  SplitMix64 rng(5);
  for (int k = 0; k < 200; ++k) {
    const PsychometricParams p{-30 + 30 * rng.uniform(), 0.05 + rng.uniform(), 0.6 * rng.uniform(),
                               0.1 * rng.uniform()};
    for (double percent : {10.0, 25.0, 50.0, 70.7, 79.4, 95.0}) {
      const auto srt = speechReceptionThreshold(p, percent);
      const bool defined = percent / 100 > p.guess && percent / 100 < 1 - p.lapse;
      ASSERT_EQ(srt.has_value(), defined) << percent << " γ " << p.guess << " λ " << p.lapse;
      if (srt) {
        EXPECT_NEAR(psychometric(p, *srt), percent / 100, 1e-12);
      }
    }
  }
  // With γ = 1/28 and no lapse, SRT50 lies just below the midpoint: F* = (0.5 − γ)/(1 − γ).
  const PsychometricParams a{-15, 0.35, 1.0 / 28, 0};
  const double f = (0.5 - 1.0 / 28) / (1 - 1.0 / 28);
  EXPECT_NEAR(*speechReceptionThreshold(a, 50), -15 + std::log(f / (1 - f)) / 0.35, 1e-12);
  EXPECT_FALSE(speechReceptionThreshold({-15, 0.35, 0.5, 0}, 50));    // γ at the level
  EXPECT_FALSE(speechReceptionThreshold({-15, 0.35, 0.0, 0.5}, 50));  // 1 − λ at the level
}

// Pooled trials drawn from true ψ per condition ("A" reference with γ = 1/28), 540 trials per cell at
// −24 to 0 dB in 3-dB steps.
TrialSet drawStudy(uint64_t seed, const std::vector<std::pair<std::string, PsychometricParams>>& truth) {
  SplitMix64 rng(seed);
  TrialSet set;
  set.source = "psychometric test";
  set.format = "generated";
  for (const auto& [cond, p] : truth)
    for (double snr = -24.0; snr <= 0.0; snr += 3.0)
      for (int t = 0; t < 540; ++t) {
        Trial tr;
        tr.subject = "S" + std::to_string(t % 20);
        tr.item = "papɐ";
        tr.condition = cond;
        tr.snr_db = snr;
        tr.correct = rng.uniform() < psychometric(p, snr);
        set.trials.push_back(tr);
      }
  return set;
}

// The demo study's case: a visual condition answered well above chance at every SNR (γ ≈ 0.3) whose
// sigmoid midpoint lies above the audio-only one. The midpoint difference says "worse"; its fitted ψ is
// above the reference's over the range of both SRTs, and the benefit must say "better". On every dataset
// whose fitted curves do not cross between the two SRTs, the benefit's sign is the sign of the gap.
TEST(AnalysisPsychometric, BenefitSignMatchesTheCurvesWhenTheyDoNotCross) {
  const PsychometricParams audio{-15, 0.35, 1.0 / 28, 0.02};
  const std::vector<std::vector<std::pair<std::string, PsychometricParams>>> studies = {
      {{"A", audio}, {"TH", {-12.5, 0.5, 0.45, 0.0}}},      // higher everywhere, later midpoint
      {{"A", audio}, {"TH", {-19, 0.30, 0.10, 0.01}}},      // higher everywhere, earlier midpoint
      {{"A", audio}, {"TH", {-11, 0.40, 1.0 / 28, 0.02}}},  // lower everywhere
  };
  int checked = 0, midpointWrong = 0;
  for (size_t k = 0; k < studies.size(); ++k)
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const Design d = buildDesign(drawStudy(seed * 31 + k, studies[k]), "A");
      PsychometricOptions o;
      o.bootstrap_resamples = 40;
      o.fixed_guess = std::vector<std::string>{"A"};
      const auto fits = fitPsychometrics(d, o);
      ASSERT_EQ(fits.size(), 2u);
      ASSERT_TRUE(fits[0].srt_db && fits[1].srt_db);
      ASSERT_TRUE(fits[1].benefit_db);
      const double lo = std::min(*fits[0].srt_db, *fits[1].srt_db) - 1;
      const double hi = std::max(*fits[0].srt_db, *fits[1].srt_db) + 1;
      int above = 0, below = 0;
      for (int i = 0; i <= 400; ++i) {
        const double x = lo + (hi - lo) * i / 400.0;
        const double gap = psychometric(fits[1].params, x) - psychometric(fits[0].params, x);
        (gap > 0 ? above : below)++;
      }
      if (above > 0 && below > 0) continue;  // the fitted curves cross: no sign to expect
      ++checked;
      EXPECT_EQ(*fits[1].benefit_db > 0, above > 0) << "study " << k << " seed " << seed;
      if (k == 0 && (fits[0].params.midpoint_db - fits[1].params.midpoint_db > 0) != (above > 0))
        ++midpointWrong;
      std::printf("study %zu seed %llu: benefit %+.2f dB, midpoint difference %+.2f dB, curves %s\n", k,
                  static_cast<unsigned long long>(seed), *fits[1].benefit_db,
                  fits[0].params.midpoint_db - fits[1].params.midpoint_db, above > 0 ? "above" : "below");
    }
  // Every dataset here is drawn from curves that do not cross; sampling rarely makes the fits cross.
  EXPECT_GE(checked, 10);
  // The first study is the case the midpoint difference gets wrong (as the issue found on the demo).
  EXPECT_GE(midpointWrong, 3);
}

TEST(AnalysisPsychometric, UndefinedSrtIsNullWithTheReasonNeverANumber) {
  // A visual condition answered right 70 % of the time even at −24 dB: at 50 % its ψ is never equal.
  const std::vector<std::pair<std::string, PsychometricParams>> truth = {{"A", {-15, 0.35, 1.0 / 28, 0.02}},
                                                                         {"AV", {-12, 0.3, 0.7, 0.0}}};
  const Design d = buildDesign(drawStudy(9, truth), "A");
  PsychometricOptions o;
  o.bootstrap_resamples = 40;
  o.fixed_guess = std::vector<std::string>{"A"};
  const auto fits = fitPsychometrics(d, o);
  ASSERT_EQ(fits.size(), 2u);
  ASSERT_TRUE(fits[0].srt_db);
  ASSERT_FALSE(fits[1].srt_db) << *fits[1].srt_db << " γ " << fits[1].params.guess;
  EXPECT_GT(fits[1].params.guess, 0.5);
  EXPECT_NE(fits[1].srt_note.find("50 %"), std::string::npos) << fits[1].srt_note;
  EXPECT_FALSE(fits[1].benefit_db);
  EXPECT_NE(fits[1].benefit_note.find("AV"), std::string::npos) << fits[1].benefit_note;
  // At 80 % correct both are defined, and the benefit is the true curves' (3.45 dB) within sampling error.
  o.srt_percent = 80;
  const auto at80 = fitPsychometrics(d, o);
  ASSERT_TRUE(at80[1].benefit_db) << at80[1].benefit_note;
  const double trueBenefit =
      *speechReceptionThreshold(truth[0].second, 80) - *speechReceptionThreshold(truth[1].second, 80);
  EXPECT_NEAR(*at80[1].benefit_db, trueBenefit, 1.0);
  ASSERT_TRUE(at80[1].benefit_lo && at80[1].benefit_hi);
  EXPECT_LT(*at80[1].benefit_lo, trueBenefit);
  EXPECT_GT(*at80[1].benefit_hi, trueBenefit);
}

}  // namespace
}  // namespace fala::analysis
