#include "fala/experiment/observer_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace fala::experiment {
namespace {

std::vector<ItemInfo> items() {
  std::vector<ItemInfo> out;
  for (const char* c : {"p", "t", "k", "f", "s", "x", "l", "lh", "r"})
    for (const char* v : {"i", "a", "u"}) out.push_back({std::string(c) + v + c + v, c});
  return out;
}

const std::map<std::string, std::string> kKinds = {
    {"A", "audio-only"}, {"AV", "video"}, {"TH", "talking-head"}};

double empirical(SimulatedObserver& o, const Stimulus& s, int n) {
  int right = 0;
  for (int i = 0; i < n; ++i) right += o.answer(s, static_cast<uint64_t>(i)) == s.item;
  return static_cast<double>(right) / n;
}

TEST(SimulatedObserver, AnswersFollowTheModelsProbability) {
  SimulatedObserver o({}, items(), kKinds, 11);
  const int n = 20000;
  for (const char* cond : {"A", "AV", "TH"})
    for (double snr : {0.0, -12.0, -24.0}) {
      const Stimulus s{"x", "papa", cond, snr, ""};
      const double p = o.pCorrect(s);
      const double sd = std::sqrt(p * (1 - p) / n);
      EXPECT_NEAR(empirical(o, s, n), p, 4.5 * sd + 1e-3)
          << cond << " " << snr;  // 4.5 SD: ~1e-5 false alarms
    }
}

TEST(SimulatedObserver, VisionHelpsAtLowSnrNotAtHigh) {
  SimulatedObserver o({}, items(), kKinds, 5);
  auto p = [&](const char* c, double snr) { return o.pCorrect({"x", "tata", c, snr, ""}); };
  EXPECT_GT(p("AV", -24) - p("A", -24), 0.3);   // the paper's real video: +44 points at −24 dB
  EXPECT_GT(p("TH", -24) - p("A", -24), 0.05);  // talking head: +10 points
  EXPECT_LT(p("AV", 0) - p("A", 0), 0.1);       // no influence at high SNR
  EXPECT_GT(p("A", 0), 0.85);
  EXPECT_GT(p("AV", -24), p("TH", -24));
}

TEST(SimulatedObserver, SameSeedSameAnswersAndWrongAnswersStayInClass) {
  SimulatedObserver a({}, items(), kKinds, 3), b({}, items(), kKinds, 3);
  int wrong = 0, inClass = 0;
  for (int i = 0; i < 3000; ++i) {
    const Stimulus s{"x", "fafa", "A", -24, ""};
    const std::string x = a.answer(s, static_cast<uint64_t>(i));
    ASSERT_EQ(x, b.answer(s, static_cast<uint64_t>(i)));
    if (x != s.item && x != "none") {
      ++wrong;
      inClass += x.rfind("f", 0) == 0;
    }
  }
  ASSERT_GT(wrong, 500);
  EXPECT_GT(static_cast<double>(inClass) / wrong, 0.5);  // q_class = 0.6 plus chance
}

}  // namespace
}  // namespace fala::experiment
