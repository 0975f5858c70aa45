// FrameQueue: frames handed out in order with the right k and pixels, drops
// counted when the consumer skips, bounded decode-ahead; and a short
// audio-locked playback under OpenAL's null driver.
#include "fala/media/frame_queue.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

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
  const auto t0 = std::chrono::steady_clock::now();
  while (queue.queued() < 5 && std::chrono::steady_clock::now() - t0 < 5s) std::this_thread::sleep_for(5ms);
  std::this_thread::sleep_for(100ms);  // time to overfill, if it would
  EXPECT_EQ(queue.queued(), 5u);
  EXPECT_FALSE(queue.decoderFinished());
  VideoFrame f;
  ASSERT_EQ(queue.frameFor(0.0, f), FrameStatus::New);  // already decoded: no wait needed
  EXPECT_EQ(queue.notReady(), 0);
}

TEST(FrameQueue, BadClipIsAnInputError) {
  EXPECT_THROW(FrameQueue(test::scratchDir("queue-bad") / "none.mkv"), InputError);
}

// The playback loop of a session: frames follow the audio clock of a real
// OpenAL source (null driver). Only order and counts are asserted, not timing.
TEST(FrameQueue, AudioLockedPlaybackShowsFramesInOrder) {
  ::setenv("ALSOFT_DRIVERS", "null", 1);
  const fs::path path = makeClip({30, 1}, 1.0);
  FrameQueue queue(path, 8);
  AudioPlayer player(ClipReader(path).readAudio());
  std::this_thread::sleep_for(50ms);  // let the decoder get ahead, as a session does before a trial
  player.start();
  VideoFrame f;
  int64_t last = -1;
  const auto t0 = std::chrono::steady_clock::now();
  FrameStatus s = FrameStatus::Same;
  while (s != FrameStatus::End && std::chrono::steady_clock::now() - t0 < 5s) {
    s = queue.frameFor(player.clock_s(), f);
    if (s == FrameStatus::New) {
      ASSERT_GT(f.index, last);
      ASSERT_EQ(f.rgba, syntheticFrame(f.index));
      last = f.index;
    }
    std::this_thread::sleep_for(1ms);
  }
  // The clock ends at the duration, 1 s = frame 30's time: past the last frame.
  EXPECT_EQ(s, FrameStatus::End);
  EXPECT_GE(last, 0);
  EXPECT_LE(last, 29);
  EXPECT_EQ(queue.presented() + queue.dropped(), 30) << "every frame is either shown or counted as dropped";
  std::cerr << "presented " << queue.presented() << ", dropped " << queue.dropped() << ", not ready "
            << queue.notReady() << "\n";
}

}  // namespace
}  // namespace fala::media
