// The face-life schedule (docs/face-life.md): deterministic, seeded, blink
// rates of Bentivoglio et al. (1997), closures of 100–150 ms, small gaze and
// head motion, each feature independent of the others.
#include "fala/motion/face_life.h"

#include <cmath>

#include <gtest/gtest.h>

namespace fala::motion {
namespace {

FaceLifeOptions allOn(uint64_t seed) {
  FaceLifeOptions o;
  o.blinks = o.gaze = o.headMotion = true;
  o.seed = seed;
  return o;
}

bool sameFrame(const FaceLifeFrame& a, const FaceLifeFrame& b) {
  return a.eyelidClosure == b.eyelidClosure && a.gazeYaw_rad == b.gazeYaw_rad &&
         a.gazePitch_rad == b.gazePitch_rad && a.headRotation_rad == b.headRotation_rad &&
         a.headTranslation_mm == b.headTranslation_mm;
}

TEST(FaceLife, SameOptionsGiveTheSameScheduleAndSeedsDiffer) {
  const auto a = FaceLifeSchedule::build(allOn(42), 20.0), b = FaceLifeSchedule::build(allOn(42), 20.0);
  const auto c = FaceLifeSchedule::build(allOn(43), 20.0);
  int differing = 0;
  for (int k = 0; k < 600; ++k) {
    EXPECT_TRUE(sameFrame(a.at(k / 30.0), b.at(k / 30.0))) << "frame " << k;
    differing += !sameFrame(a.at(k / 30.0), c.at(k / 30.0));
  }
  EXPECT_GT(differing, 300) << "another seed gives another schedule";
  // A longer clip starts with the same schedule (blinks are drawn in time order).
  const auto longer = FaceLifeSchedule::build(allOn(42), 60.0);
  for (int k = 0; k < 600; ++k) EXPECT_TRUE(sameFrame(a.at(k / 30.0), longer.at(k / 30.0))) << k;
}

TEST(FaceLife, BlinkRateOverAMinuteIsWithinTheLiteratureRange) {
  for (double rate : {kBlinkRateRest_per_min, kBlinkRateConversation_per_min})
    for (uint64_t seed = 1; seed <= 50; ++seed) {
      FaceLifeOptions o;
      o.blinks = true;
      o.seed = seed;
      o.blinkRate_per_min = rate;
      const auto s = FaceLifeSchedule::build(o, 60.0);
      const auto n = static_cast<double>(s.blinks().size());
      EXPECT_GE(n, 15.0) << "seed " << seed;
      EXPECT_LE(n, 30.0) << "seed " << seed;
      EXPECT_NEAR(n, rate, 1.0) << "seed " << seed;
    }
}

TEST(FaceLife, ABlinkClosesTheLidsWithinAHundredAndFiftyMilliseconds) {
  FaceLifeOptions o;
  o.blinks = true;
  const auto s = FaceLifeSchedule::build(o, 30.0);
  ASSERT_FALSE(s.blinks().empty());
  for (const Blink& b : s.blinks()) {
    EXPECT_GE(b.duration_s, 0.100);
    EXPECT_LE(b.duration_s, 0.150);
    double peak = 0;
    for (int i = 0; i <= 150; ++i) peak = std::max(peak, s.at(b.start_s + i * 0.001).eyelidClosure);
    EXPECT_GT(peak, 0.99) << "the lids close fully";
    EXPECT_EQ(s.at(b.start_s - 0.001).eyelidClosure, 0.0);
    EXPECT_EQ(s.at(b.start_s + b.duration_s + 0.001).eyelidClosure, 0.0);
  }
  // At 30 fps some frame of every blink shows the lids more than half closed.
  for (const Blink& b : s.blinks()) {
    double best = 0;
    for (int k = static_cast<int>(b.start_s * 30); k <= static_cast<int>((b.start_s + b.duration_s) * 30) + 1;
         ++k)
      best = std::max(best, s.at(k / 30.0).eyelidClosure);
    EXPECT_GT(best, 0.5) << "blink at " << b.start_s;
  }
}

TEST(FaceLife, GazeAndHeadMotionStaySmall) {
  const auto s = FaceLifeSchedule::build(allOn(7), 60.0);
  const double deg = std::acos(-1.0) / 180.0;
  EXPECT_GE(s.gazeShifts().size(), 20u);  // about one per 1.8 s
  double maxYaw = 0, maxHead = 0, maxShift = 0;
  for (int k = 0; k < 1800; ++k) {
    const FaceLifeFrame f = s.at(k / 30.0);
    maxYaw = std::max(maxYaw, std::abs(f.gazeYaw_rad));
    for (int c = 0; c < 3; ++c) {
      maxHead = std::max(maxHead, std::abs(f.headRotation_rad[c]));
      maxShift = std::max(maxShift, std::abs(f.headTranslation_mm[c]));
    }
  }
  EXPECT_LE(maxYaw, 2.5 * deg + 1e-12);
  EXPECT_GT(maxYaw, 0.5 * deg);
  EXPECT_LE(maxHead, 1.0 * deg + 1e-12);
  EXPECT_GT(maxHead, 0.2 * deg);
  EXPECT_LE(maxShift, 1.0 + 1e-12);
}

TEST(FaceLife, OffIsStillAndFeaturesAreIndependent) {
  const auto off = FaceLifeSchedule::build(FaceLifeOptions{}, 10.0);
  for (int k = 0; k < 300; ++k) EXPECT_TRUE(sameFrame(off.at(k / 30.0), FaceLifeFrame{}));
  FaceLifeOptions blinksOnly;
  blinksOnly.blinks = true;
  blinksOnly.seed = 9;
  const auto a = FaceLifeSchedule::build(blinksOnly, 30.0), b = FaceLifeSchedule::build(allOn(9), 30.0);
  ASSERT_EQ(a.blinks().size(), b.blinks().size());
  for (size_t i = 0; i < a.blinks().size(); ++i) EXPECT_EQ(a.blinks()[i].start_s, b.blinks()[i].start_s);
  EXPECT_EQ(describe(blinksOnly), "blinks");
  EXPECT_EQ(describe(allOn(1)), "blinks gaze head");
  EXPECT_EQ(describe(FaceLifeOptions{}), "off");
}

}  // namespace
}  // namespace fala::motion
