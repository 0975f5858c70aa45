// AudioPlayer under OpenAL Soft's null driver (no sound card): the clock is
// monotone, ends at the buffer's duration and freezes on stop(). Nothing here
// compares it with the wall clock (the estimator behind it is tested on a fake
// clock: recent_max_test.cpp); waits are bounded only to end a hung test.
#include "fala/media/audio_player.h"

#include <chrono>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>

#include "fala/media/audio.h"

namespace fala::media {
namespace {

using Clock = std::chrono::steady_clock;

class AudioPlayerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ::setenv("ALSOFT_DRIVERS", "null", 1); }  // before any device is opened
};

AudioBuffer silence(double seconds, int rate, int channels, SampleEncoding e) {
  return fromDouble(std::vector<double>(static_cast<size_t>(seconds * rate) * channels, 0.0), rate, channels,
                    e);
}

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

TEST_F(AudioPlayerTest, ClockIsMonotoneAndEndsAtDuration) {
  AudioPlayer player(silence(1.0, 48000, 2, SampleEncoding::Pcm24));
  EXPECT_DOUBLE_EQ(player.duration_s(), 1.0);
  EXPECT_EQ(player.clock_s(), 0.0);
  EXPECT_FALSE(player.isPlaying());
  std::cerr << "device: " << player.deviceName() << ", latency-compensated: " << player.latencyCompensated()
            << "\n";

  player.start();
  const Clock::time_point t0 = Clock::now();
  double previous = 0.0;
  int distinct = 0;  // how many times the clock moved on
  while (player.isPlaying() && secondsSince(t0) < 30.0) {
    const double c = player.clock_s();
    ASSERT_GE(c, previous) << "the clock stepped back";
    ASSERT_LE(c, 1.0);
    distinct += c > previous;
    previous = c;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_FALSE(player.isPlaying()) << "still playing after 30 s of a 1-s buffer";
  EXPECT_EQ(player.clock_s(), 1.0);
  EXPECT_GT(distinct, 1) << "the clock jumped from 0 to the end";
}

TEST_F(AudioPlayerTest, StopFreezesAndStartRestarts) {
  AudioPlayer player(silence(2.0, 16000, 1, SampleEncoding::Float32));
  player.start();
  const Clock::time_point t0 = Clock::now();
  while (player.clock_s() < 0.5 && secondsSince(t0) < 30.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  player.stop();
  EXPECT_FALSE(player.isPlaying());
  const double frozen = player.clock_s();
  EXPECT_GE(frozen, 0.5);
  EXPECT_LT(frozen, 2.0);
  for (int i = 0; i < 50; ++i) {  // the clock no longer moves, however often it is read
    EXPECT_EQ(player.clock_s(), frozen);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }

  player.start();
  // From the first sample again: it would take half a second between these two calls to reach `frozen`.
  EXPECT_LT(player.clock_s(), frozen) << "start() plays from the first sample again";
  EXPECT_TRUE(player.isPlaying());
}

TEST_F(AudioPlayerTest, ManyChannelsAndEveryEncodingPlay) {
  for (SampleEncoding e : {SampleEncoding::Pcm16, SampleEncoding::Pcm32, SampleEncoding::Float64}) {
    AudioPlayer player(silence(0.1, 44100, 6, e));
    player.start();
    const Clock::time_point t0 = Clock::now();
    while (player.isPlaying() && secondsSince(t0) < 3.0)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_EQ(player.clock_s(), player.duration_s());
  }
}

TEST_F(AudioPlayerTest, EmptyBufferIsRefused) {
  EXPECT_THROW(AudioPlayer(AudioBuffer{}), std::invalid_argument);
}

}  // namespace
}  // namespace fala::media
