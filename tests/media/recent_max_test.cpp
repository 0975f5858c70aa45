// The audio clock's estimator on a fake clock (times given, no wall clock):
// the largest recent report wins, an old one is forgotten after the window
// (12 buckets of 250 ms: 2.75–3 s), clear() forgets everything.
#include "fala/media/recent_max.h"

#include <gtest/gtest.h>

namespace fala::media {
namespace {

TEST(RecentMax, TheLargestReportWithinTheWindowIsTheEstimate) {
  RecentMax m;
  double e = 0;
  EXPECT_FALSE(m.get(10.0, e));  // nothing reported yet
  // Reports of (time heard − clock): each at most the truth, so the largest is best.
  m.add(-0.030, 10.00);
  m.add(-0.010, 10.10);
  m.add(-0.020, 10.30);
  ASSERT_TRUE(m.get(10.30, e));
  EXPECT_DOUBLE_EQ(e, -0.010);
  ASSERT_TRUE(m.get(12.70, e));  // 2.6 s after the best report: still in the window
  EXPECT_DOUBLE_EQ(e, -0.010);
}

TEST(RecentMax, AnOldReportIsForgottenSoTheEstimateCanComeDown) {
  // A device that lost time (an underrun): later reports are all lower.
  RecentMax m;
  // Reports every 250 ms, read as they come (the clock only moves forward).
  m.add(0.000, 100.0);
  for (int n = 1; n <= 11; ++n) m.add(-0.050, 100.0 + 0.25 * n);  // up to 102.75 s
  double e = 0;
  ASSERT_TRUE(m.get(102.9, e));
  EXPECT_DOUBLE_EQ(e, 0.000);  // the bucket of 100.0 s is still inside (100.0 + 2.75 ≤ 102.9 < 103.0)
  m.add(-0.050, 103.0);
  ASSERT_TRUE(m.get(103.0, e));
  EXPECT_DOUBLE_EQ(e, -0.050);  // 12 buckets later it is gone
  // Nothing reported for a whole window: no estimate (AudioPlayer: the source has ended).
  EXPECT_FALSE(m.get(107.0, e));
}

TEST(RecentMax, ClearForgetsEverything) {
  RecentMax m;
  m.add(0.5, 1.0);
  m.clear();
  double e = 0;
  EXPECT_FALSE(m.get(1.0, e));
  m.add(-0.2, 1.1);
  ASSERT_TRUE(m.get(1.1, e));
  EXPECT_DOUBLE_EQ(e, -0.2);
}

}  // namespace
}  // namespace fala::media
