// AudioPlayer under OpenAL Soft's null driver (no sound card): the clock
// follows the wall clock loosely (bounds of ±50 %, never tighter: tests do not
// assert timing), is monotone, and ends at the buffer's duration.
#include "fala/media/audio_player.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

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

TEST_F(AudioPlayerTest, ClockFollowsWallTimeIsMonotoneAndEndsAtDuration) {
  AudioPlayer player(silence(1.0, 48000, 2, SampleEncoding::Pcm24));
  EXPECT_DOUBLE_EQ(player.duration_s(), 1.0);
  EXPECT_EQ(player.clock_s(), 0.0);
  EXPECT_FALSE(player.isPlaying());
  std::cerr << "device: " << player.deviceName() << ", latency-compensated: " << player.latencyCompensated()
            << "\n";

  player.start();
  const Clock::time_point t0 = Clock::now();
  double previous = 0.0, atHalf = -1.0;
  while (player.isPlaying() && secondsSince(t0) < 5.0) {
    const double c = player.clock_s();
    ASSERT_GE(c, previous) << "the clock stepped back";
    ASSERT_LE(c, 1.0);
    previous = c;
    if (atHalf < 0.0 && secondsSince(t0) >= 0.5) atHalf = c;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double elapsed = secondsSince(t0);
  EXPECT_FALSE(player.isPlaying()) << "still playing after 5 s of a 1-s buffer";
  EXPECT_EQ(player.clock_s(), 1.0);
  EXPECT_GT(elapsed, 0.5) << "a 1-s buffer finished in " << elapsed << " s";
  EXPECT_LT(elapsed, 1.5);
  EXPECT_GT(atHalf, 0.25) << "clock after 0.5 s of wall time";
  EXPECT_LT(atHalf, 0.75);
}

TEST_F(AudioPlayerTest, StopFreezesAndStartRestarts) {
  AudioPlayer player(silence(2.0, 16000, 1, SampleEncoding::Float32));
  player.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  player.stop();
  EXPECT_FALSE(player.isPlaying());
  const double frozen = player.clock_s();
  EXPECT_GT(frozen, 0.15);
  EXPECT_LT(frozen, 0.45);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(player.clock_s(), frozen);

  player.start();
  EXPECT_LT(player.clock_s(), 0.1) << "start() plays from the first sample again";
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
