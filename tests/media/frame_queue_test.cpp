// FrameQueue: frames handed out in order with the right k and pixels, drops
// counted when the consumer skips, bounded decode-ahead, playback on a fake
// clock (exact counts), and a short audio-locked playback under OpenAL's null
// driver. No sleeps: the tests wait on the queue's own conditions.
#include "fala/media/frame_queue.h"

#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/media/audio_player.h"

#include "media_test_util.h"
#include "support/test_support.h"

namespace fala::media {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test_util::kH;
using test_util::kW;
using test_util::syntheticFrame;

/// A 2-s, 30-fps clip (60 frames) with 16 kHz mono audio.
fs::path makeClip(FrameRate fps = {30, 1}, double seconds = 2.0) {
  const fs::path path = test::scratchDir("queue") / "clip.mkv";
  test_util::writeClip(path, {kW, kH, fps}, test_util::noiseAudio(seconds, 16000, 1, SampleEncoding::Pcm16));
  return path;
}

TEST(FrameQueue, EveryFrameInOrderAtItsTime) {
  const FrameRate fps{30000, 1001};
  FrameQueue queue(makeClip(fps), 4);
  ASSERT_EQ(queue.info().frameCount, 60);  // ceil(2 s × 29.97)
  VideoFrame f;
  for (int64_t k = 0; k < 60; ++k) {
    const double t = fps.frameTime_s(k);  // exactly k / fps lands on k
    ASSERT_EQ(queue.frameFor(t, f, 2000ms), FrameStatus::New) << "frame " << k;
    ASSERT_EQ(f.index, k);
    ASSERT_EQ(f.pts_s, t);
    ASSERT_EQ(f.rgba, syntheticFrame(k));
    // Just before the next frame's time, it is still frame k.
    ASSERT_EQ(queue.frameFor(fps.frameTime_s(k + 1) - 1e-6, f), FrameStatus::Same);
  }
  EXPECT_EQ(queue.frameFor(2.1, f), FrameStatus::End);
  EXPECT_EQ(queue.dropped(), 0);
  EXPECT_EQ(queue.presented(), 60);
}

TEST(FrameQueue, SkippedFramesAreDroppedAndCounted) {
  FrameQueue queue(makeClip(), 8);
  VideoFrame f;
  EXPECT_EQ(queue.frameFor(-0.5, f), FrameStatus::Same);  // before the clip starts
  ASSERT_EQ(queue.frameFor(0.0, f, 2000ms), FrameStatus::New);
  EXPECT_EQ(f.index, 0);
  ASSERT_EQ(queue.frameFor(5.5 / 30.0, f, 2000ms), FrameStatus::New);  // k = floor(5.5) = 5
  EXPECT_EQ(f.index, 5);
  EXPECT_EQ(f.rgba, syntheticFrame(5));
  EXPECT_EQ(queue.dropped(), 4);  // frames 1–4
  ASSERT_EQ(queue.frameFor(20.0 / 30.0, f, 2000ms), FrameStatus::New);
  EXPECT_EQ(f.index, 20);
  EXPECT_EQ(queue.dropped(), 4 + 14);
  EXPECT_EQ(queue.frameFor(0.1, f), FrameStatus::Same);  // time going back shows nothing new
  // Past the end: the 39 frames 21–59 are dropped too.
  EXPECT_EQ(queue.frameFor(10.0, f), FrameStatus::End);
  EXPECT_EQ(queue.dropped(), 4 + 14 + 39);
  EXPECT_EQ(queue.presented(), 3);
}

TEST(FrameQueue, DecodesAheadButNoMoreThanItsCapacity) {
  FrameQueue queue(makeClip(), 5);
  // Held back by the full queue (the sixth frame decoded, waiting for space): no sleep, no guess.
  ASSERT_TRUE(queue.waitUntilDecoderWaits(30s));
  EXPECT_EQ(queue.queued(), 5u);
  EXPECT_FALSE(queue.decoderFinished());
  VideoFrame f;
  ASSERT_EQ(queue.frameFor(0.0, f), FrameStatus::New);  // already decoded: no wait needed
  EXPECT_EQ(queue.notReady(), 0);
  // One taken, one more decoded: full again, never beyond.
  ASSERT_TRUE(queue.waitUntilDecoderWaits(30s));
  EXPECT_EQ(queue.queued(), 5u);
}

TEST(FrameQueue, BadClipIsAnInputError) {
  EXPECT_THROW(FrameQueue(test::scratchDir("queue-bad") / "none.mkv"), InputError);
}

/// A clock the test advances by hand, one tick at a time: the audio time a
/// session would read at tick n is n / rate (computed, never accumulated).
struct FakeClock {
  double rate_hz;
  int64_t ticks = 0;
  double now_s() const { return static_cast<double>(ticks) / rate_hz; }
  void tick() { ++ticks; }
};

// The playback loop of a session, on a fake audio clock ticking at a display's
// 120 Hz: every frame is shown once, in order, at its time; none late, none
// dropped (the wait stands for the decoder's head start, as a session's).
TEST(FrameQueue, AudioLockedPlaybackOnAFakeClockShowsEveryFrameOnce) {
  const fs::path path = makeClip({30, 1}, 1.0);
  FrameQueue queue(path, 8);
  FakeClock clock{120.0};
  VideoFrame f;
  int64_t last = -1;
  FrameStatus s = FrameStatus::Same;
  for (; clock.ticks < 1000 && s != FrameStatus::End; clock.tick()) {
    s = queue.frameFor(clock.now_s(), f, 30s);
    if (s == FrameStatus::New) {
      ASSERT_EQ(f.index, last + 1) << "at " << clock.now_s() << " s";
      ASSERT_EQ(f.index, clock.ticks / 4);  // 120 Hz ticks, 30 fps: a new frame every 4th tick
      ASSERT_EQ(f.rgba, syntheticFrame(f.index));
      last = f.index;
    }
    ASSERT_NE(s, FrameStatus::NotReady);
  }
  EXPECT_EQ(s, FrameStatus::End);
  EXPECT_EQ(last, 29);
  EXPECT_EQ(queue.presented(), 30);
  EXPECT_EQ(queue.dropped(), 0);
  EXPECT_EQ(queue.notReady(), 0);
}

// A consumer slower than the frame rate (a fake clock at 12 Hz, 2.5 frames a
// tick): exactly the frames between two ticks are dropped, and counted.
TEST(FrameQueue, ASlowConsumerOnAFakeClockDropsExactlyTheSkippedFrames) {
  FrameQueue queue(makeClip({30, 1}, 1.0), 8);
  FakeClock clock{12.0};
  VideoFrame f;
  std::vector<int64_t> shown;
  FrameStatus s = FrameStatus::Same;
  for (; clock.ticks < 100 && s != FrameStatus::End; clock.tick()) {
    s = queue.frameFor(clock.now_s(), f, 30s);
    if (s == FrameStatus::New) shown.push_back(f.index);
  }
  // floor(n × 30 / 12) for n = 0 … 11: 0 2 5 7 10 12 15 17 20 22 25 27.
  EXPECT_EQ(shown, (std::vector<int64_t>{0, 2, 5, 7, 10, 12, 15, 17, 20, 22, 25, 27}));
  EXPECT_EQ(queue.presented(), 12);
  EXPECT_EQ(queue.dropped(), 30 - 12);
}

// With a real OpenAL source (null driver) the frames follow its clock in
// order; only order and counts are asserted, never timing.
TEST(FrameQueue, AudioLockedPlaybackShowsFramesInOrder) {
  ::setenv("ALSOFT_DRIVERS", "null", 1);
  const fs::path path = makeClip({30, 1}, 1.0);
  FrameQueue queue(path, 8);
  AudioPlayer player(ClipReader(path).readAudio());
  ASSERT_TRUE(queue.waitUntilDecoderWaits(30s));  // the decoder ahead, as a session has it before a trial
  player.start();
  VideoFrame f;
  int64_t last = -1;
  FrameStatus s = FrameStatus::Same;
  const auto t0 = std::chrono::steady_clock::now();  // only to end a hung test
  while (s != FrameStatus::End && std::chrono::steady_clock::now() - t0 < 30s) {
    s = queue.frameFor(player.clock_s(), f, 2ms);
    if (s == FrameStatus::New) {
      ASSERT_GT(f.index, last);
      ASSERT_EQ(f.rgba, syntheticFrame(f.index));
      last = f.index;
    }
    if (s == FrameStatus::Same || s == FrameStatus::NotReady) std::this_thread::yield();
  }
  // The clock ends at the duration, 1 s = frame 30's time: past the last frame.
  EXPECT_EQ(s, FrameStatus::End);
  EXPECT_GE(last, 0);
  EXPECT_LE(last, 29);
  EXPECT_EQ(queue.presented() + queue.dropped(), 30) << "every frame is either shown or counted as dropped";
}

}  // namespace
}  // namespace fala::media
