// AvClipPlayer under OpenAL Soft's null device: a clip played the way the
// window plays it (frame 0 pre-rolled, then frame after frame from the
// decode-ahead queue) hands out every frame once, in order, with its pixels;
// the audio clock never steps back and ends exactly at the clip's duration;
// a replay starts over. No timing is asserted: the decoder is waited for as
// long as it takes, and presentation times are whatever the clock says.
#include <chrono>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fala/experiment/playback.h"
#include "fala/media/clip.h"

#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr int kW = 32, kH = 24;

/// A 0.5-s clip at 30 fps whose frame k has red = 8 k.
fs::path writeClip(const fs::path& dir) {
  const fs::path path = dir / "clip.mkv";
  std::vector<double> tone(8000);
  for (size_t n = 0; n < tone.size(); ++n) tone[n] = 0.1 * ((n / 20) % 2 ? 1 : -1);
  media::VideoFormat v;
  v.width = kW;
  v.height = kH;
  v.fps = {30, 1};
  media::ClipWriter w(path, v, media::fromDouble(tone, 16000, 1, media::SampleEncoding::Pcm16));
  for (int64_t k = 0; k < w.framesExpected(); ++k) {
    std::vector<uint8_t> rgba(static_cast<size_t>(kW) * kH * 4, 255);
    for (size_t p = 0; p < rgba.size(); p += 4) rgba[p] = static_cast<uint8_t>(8 * k);
    w.writeFrame(rgba);
  }
  w.finish();
  return path;
}

class PlaybackClock : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ::setenv("ALSOFT_DRIVERS", "null", 1); }  // before any device is opened
};

/// One play as the window drives it; returns the clock samples taken meanwhile.
std::vector<double> playThrough(AvClipPlayer& player) {
  std::vector<double> clock;
  player.play();
  EXPECT_TRUE(player.armed());
  EXPECT_TRUE(player.playing()) << "an armed player counts as playing";
  media::VideoFrame f;
  EXPECT_TRUE(player.firstFrame(f));
  EXPECT_EQ(f.index, 0);
  player.startAudio();
  EXPECT_FALSE(player.armed());
  player.presented(0, player.clock_s());
  for (int64_t k = 1; k < player.frameCount(); ++k) {
    EXPECT_EQ(player.frame(k, f, 2s), media::FrameStatus::New) << "frame " << k;
    EXPECT_EQ(f.index, k);
    EXPECT_EQ(f.rgba.at(0), 8 * k) << "the pixels of frame " << k;
    while (player.clock_s() < player.frameTime_s(k) && player.playing()) {
      clock.push_back(player.clock_s());
      std::this_thread::sleep_for(1ms);
    }
    player.presented(k, player.clock_s());
  }
  EXPECT_EQ(player.frame(player.frameCount(), f, 0us), media::FrameStatus::End);
  const auto giveUp = std::chrono::steady_clock::now() + 10s;
  while (player.playing() && std::chrono::steady_clock::now() < giveUp) {
    clock.push_back(player.clock_s());
    std::this_thread::sleep_for(1ms);
  }
  clock.push_back(player.clock_s());
  return clock;
}

TEST_F(PlaybackClock, EveryFrameOnceInOrderAndAClockThatNeverStepsBack) {
  const fs::path dir = test::scratchDir("playback-clock");
  writeClip(dir);
  AvClipPlayer player(dir);
  player.load(Stimulus{"clip.mkv", "papa", "audio", 0, ""});
  ASSERT_EQ(player.frameCount(), 15);     // ceil(0.5 s × 30)
  for (int play = 0; play < 2; ++play) {  // the second play is a replay: a fresh decoder, the clock from 0
    const std::vector<double> clock = playThrough(player);
    for (size_t i = 1; i < clock.size(); ++i) ASSERT_GE(clock[i], clock[i - 1]) << "the clock stepped back";
    EXPECT_FALSE(player.playing()) << "still playing 10 s after a 0.5-s clip";
    EXPECT_EQ(clock.back(), 0.5) << "the clock ends at the clip's duration";
    const PlaybackReport r = player.report();
    EXPECT_EQ(r.shownFrames, 15);
    EXPECT_EQ(r.droppedFrames, 0);
    const nlohmann::json log = nlohmann::json::parse(r.frameLog);
    ASSERT_EQ(log.size(), 15u);
    for (size_t k = 1; k < log.size(); ++k) {
      EXPECT_EQ(log[k][0], static_cast<int>(k));
      EXPECT_GE(log[k][1].get<double>(), log[k - 1][1].get<double>()) << "presentations out of order";
      // Frame k was presented once the clock had reached k / fps (k ≥ 1).
      EXPECT_GE(log[k][1].get<double>(), 1000.0 * static_cast<double>(k) / 30 - 0.01);
    }
  }
}

}  // namespace
}  // namespace fala::experiment
