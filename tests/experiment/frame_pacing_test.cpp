// The voting window's frame pacing rule on a fake clock (docs/session-gui.md,
// "A/V sync"): the frame presented next, the frames dropped, the decoder's
// budget and the swap target, for given audio times and lead times.
#include "fala/experiment/frame_pacing.h"

#include <vector>

#include <gtest/gtest.h>

namespace fala::experiment {
namespace {

constexpr media::FrameRate k30{30, 1};

TEST(FramePacing, OnTimeTheNextFrameIsPresentedWithTheTimeLeftAsBudget) {
  // Frame 3 is due at 0.1 s; at 0.080 s with 10 ms of lead it can be drawn in time.
  const PacingStep s = nextPacedFrame(3, 60, 0.080, 0.010, k30);
  ASSERT_EQ(s.action, PacingStep::Action::Present);
  EXPECT_EQ(s.frame, 3);
  EXPECT_EQ(s.dropped, 0);
  EXPECT_NEAR(s.decodeBudget_s, 0.1 - 0.010 - 0.080, 1e-12);
}

TEST(FramePacing, FramesWhoseSuccessorIsDueBeforeTheyCouldBeShownAreDropped) {
  // At 0.205 s with 10 ms of lead (0.215 s): the successors of frames 3, 4 and 5
  // (0.1333, 0.1667, 0.2 s) are due by then, so those are dropped; frame 7 is not
  // (0.2333 s), so frame 6 (due 0.2 s) is shown, late.
  const PacingStep s = nextPacedFrame(3, 60, 0.205, 0.010, k30);
  EXPECT_EQ(s.frame, 6);
  EXPECT_EQ(s.dropped, 3);
  EXPECT_EQ(s.decodeBudget_s, 0.0);  // already due: no waiting for the decoder
}

TEST(FramePacing, TheLeadTimeDecidesAtTheBoundary) {
  // Exactly when now + lead reaches the successor's time, the frame is dropped
  // (32 fps and lead 1/128 s: every sum exact in binary).
  const media::FrameRate f32{32, 1};
  EXPECT_EQ(nextPacedFrame(0, 60, 1.0 / 32 - 1.0 / 128, 1.0 / 128, f32).frame, 1);
  EXPECT_EQ(nextPacedFrame(0, 60, 1.0 / 32 - 1.0 / 128 - 1.0 / 1048576, 1.0 / 128, f32).frame, 0);
}

TEST(FramePacing, TheLastFrameIsNeverDroppedAndThenTheAudioTailPlays) {
  const PacingStep late = nextPacedFrame(50, 60, 9.0, 0.010, k30);  // long past the clip's end
  EXPECT_EQ(late.frame, 59);
  EXPECT_EQ(late.dropped, 9);
  EXPECT_EQ(nextPacedFrame(60, 60, 9.0, 0.010, k30).action, PacingStep::Action::AudioTail);
}

TEST(FramePacing, AFakeClockAtTheDisplayRateShowsEveryFrameAndSwapsOnTime) {
  // A pacer that presents frame k at its swap target: the clock runs from
  // target to target; nothing is ever dropped, each frame is shown once.
  const media::FrameRate ntsc{30000, 1001};
  const double lead_s = 0.008, swap_s = 0.0005;
  int64_t next = 0;
  std::vector<int64_t> shown;
  for (double now_s = -0.004; next < 90;) {
    const PacingStep s = nextPacedFrame(next, 90, now_s, lead_s, ntsc);
    ASSERT_EQ(s.action, PacingStep::Action::Present);
    ASSERT_EQ(s.dropped, 0) << "at " << now_s;
    shown.push_back(s.frame);
    now_s = swapTarget_s(s.frame, ntsc, swap_s) + swap_s;  // the swap returns at k / fps
    EXPECT_NEAR(now_s, ntsc.frameTime_s(s.frame), 1e-12);
    next = s.frame + 1;
  }
  ASSERT_EQ(shown.size(), 90u);
  for (int64_t k = 0; k < 90; ++k) EXPECT_EQ(shown[static_cast<size_t>(k)], k);
}

TEST(FramePacing, AStalledClockThenACatchUpDropsExactlyTheFramesMissed) {
  // The fake clock stalls at 0.5 s (frames 0…15 shown) and jumps to 1.0 s.
  const PacingStep s = nextPacedFrame(16, 90, 1.0, 0.008, k30);
  // 1.008 ≥ (j + 1)/30 for j ≤ 29: frames 16…29 dropped, frame 30 (due 1.0 s) shown.
  EXPECT_EQ(s.frame, 30);
  EXPECT_EQ(s.dropped, 14);
}

TEST(RecentMedian, StartsAtItsInitialValueAndFollowsTheMedianOfTheLastValues) {
  RecentMedian m(5, 0.008);
  EXPECT_DOUBLE_EQ(m.get(), 0.008);
  m.add(0.050);  // one slow frame does not move it
  EXPECT_DOUBLE_EQ(m.get(), 0.008);
  for (int i = 0; i < 5; ++i) m.add(0.002);
  EXPECT_DOUBLE_EQ(m.get(), 0.002);  // only the last five count
  m.add(0.010);
  m.add(0.012);
  EXPECT_DOUBLE_EQ(m.get(), 0.002);  // 0.002 0.002 0.002 0.010 0.012
  m.add(0.011);
  EXPECT_DOUBLE_EQ(m.get(), 0.010);  // 0.002 0.002 0.010 0.012 0.011
}

}  // namespace
}  // namespace fala::experiment
