// SRTs of adaptive tracks and the benefit tests, against hand values and R
// (tests/fixtures/analysis/oracle_srt.R, values committed in tests/reference/r-oracle/).
#include "fala/analysis/adaptive_srt.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "fala/core/random.h"

#include "r_oracle.h"

namespace fala::analysis {
namespace {

Trial adaptiveTrial(const std::string& subject, const std::string& condition, int k, double snr,
                    bool reversal, int srtReversals) {
  Trial t;
  t.subject = subject;
  t.condition = condition;
  t.snr_db = snr;
  t.item = "papa";
  AdaptiveInfo a;
  a.track = condition;
  a.track_trial = k;
  a.reversal = reversal;
  a.srt_reversals = srtReversals;
  a.rule = "1-up-1-down";
  t.adaptive = a;
  return t;
}

TEST(AdaptiveSrt, TheSrtIsTheMeanOfTheLastReversalsAndATrackWithTooFewHasNone) {
  std::vector<Trial> trials;
  const double snr[] = {0, -4, -8, -4, -6, -4, -6, -8};
  const bool rev[] = {false, false, true, true, true, true, false, false};
  for (int k = 0; k < 8; ++k) trials.push_back(adaptiveTrial("S1", "audio", k, snr[k], rev[k], 3));
  for (int k = 0; k < 3; ++k) trials.push_back(adaptiveTrial("S1", "head", k, -2.0 * k, k == 1, 3));
  const AdaptiveAnalysis a = analyseAdaptive(trials, {"audio", "head"}, "audio");
  ASSERT_EQ(a.tracks.size(), 2u);
  ASSERT_TRUE(a.tracks[0].srt_db);
  EXPECT_DOUBLE_EQ(*a.tracks[0].srt_db, (-4.0 - 6.0 - 4.0) / 3);  // the last three of −8, −4, −6, −4
  EXPECT_FALSE(a.tracks[1].srt_db);
  EXPECT_EQ(a.tracks[1].reversals, 1);
  EXPECT_TRUE(a.benefits.empty());  // no subject with an SRT in both conditions
  EXPECT_FALSE(a.notes.empty());
}

TEST(AdaptiveSrtOracle, SrtsBenefitsAndPairedTestsAgreeWithR) {
  // 12 subjects × 3 conditions of random-walk tracks, reversals where the walk turns.
  SplitMix64 rng(20261217);
  std::vector<Trial> trials;
  std::string csv = "subject,condition,track_trial,snr_db,reversal,srt_reversals\n";
  for (int s = 0; s < 12; ++s)
    for (const std::string c : {"audio", "head", "video"}) {
      const std::string subject = "S" + std::to_string(10 + s);
      double snr = 0, lastMove = 0;
      for (int k = 0; k < 60; ++k) {
        const double move = rng.uniform() < 0.5 + (c == "audio" ? 0.0 : 0.04) + snr / 40.0 ? -2.0 : 2.0;
        const bool reversal = lastMove != 0 && move != lastMove;
        trials.push_back(adaptiveTrial(subject, c, k, snr, reversal, 6));
        char row[160];
        std::snprintf(row, sizeof row, "%s,%s,%d,%.17g,%d,6\n", subject.c_str(), c.c_str(), k, snr,
                      reversal ? 1 : 0);
        csv += row;
        snr += move;
        lastMove = move;
      }
    }
  const auto dir = fala::test::scratchDir("srt-oracle");
  fala::test::writeText(dir / "tracks.csv", csv);
  ASSERT_TRUE(
      test::runRscriptCached("oracle_srt.R", {(dir / "tracks.csv").string()}, "audio", dir / "out.csv"));
  const std::map<std::string, double> r = test::readKeyValues(dir / "out.csv");
  const AdaptiveAnalysis a = analyseAdaptive(trials, {"audio", "head", "video"}, "audio");
  ASSERT_EQ(a.tracks.size(), 36u);
  for (const TrackResult& t : a.tracks) {
    ASSERT_TRUE(t.srt_db) << t.subject << " " << t.condition << " " << t.reversals << " reversals, "
                          << t.points.size() << " trials";
    EXPECT_TRUE(test::nearRel(*t.srt_db, r.at("srt:" + t.subject + ":" + t.condition), 1e-12));
  }
  ASSERT_EQ(a.benefits.size(), 2u);
  for (const SrtBenefit& b : a.benefits) {
    const std::string k = "benefit:" + b.condition + ":";
    EXPECT_EQ(static_cast<double>(b.subjects.size()), r.at(k + "n"));
    EXPECT_TRUE(test::nearRel(b.mean_db, r.at(k + "mean"), 1e-12));
    ASSERT_TRUE(b.t.p);
    EXPECT_TRUE(test::nearRel(b.t.statistic, r.at(k + "t"), 1e-9));
    EXPECT_TRUE(test::nearP(*b.t.p, r.at(k + "p_t")));
    EXPECT_TRUE(test::nearRel(b.wilcoxon.statistic, r.at(k + "v"), 1e-12));
    ASSERT_TRUE(b.wilcoxon.p);
    EXPECT_TRUE(test::nearP(*b.wilcoxon.p, r.at(k + "p_w"), 1e-6)) << b.wilcoxon.method;
  }
}

}  // namespace
}  // namespace fala::analysis
