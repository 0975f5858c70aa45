// `fala preview` under Xvfb with OpenAL Soft's null driver (ctest entry
// compose.preview runs this binary through xvfb-run): it opens its window,
// plays the demo utterance once, draws frames locked to the audio clock, and
// its last frame shows the head.
#include <cstdlib>
#include <regex>

#include <gtest/gtest.h>

#include "fala/render/image.h"
#include "fala/render/image_measures.h"

#include "support/test_support.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;

TEST(Preview, PlaysTheDemoOnceDrawingFramesOnTheAudioClock) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no DISPLAY: run through ctest (xvfb-run)";
  const fs::path dir = scratchDir("preview");
  const fs::path shot = dir / "last.png";
  // The demo audio is the committed synthetic track (tools/make_demo_audio.cpp).
  const RunResult r = runFala({"preview", (sourceDir() / "data/demo/eu-falo-papa.wav").string(),
                               (sourceDir() / "data/demo/eu-falo-papa.TextGrid").string(), "--size",
                               "320x240", "--exit-after-playback", "--screenshot", shot.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      r.out, m, std::regex(R"((\d+) frames drawn in ([0-9.]+) s .* clock at ([0-9.]+) of ([0-9.]+) s)")))
      << r.out;
  const int drawn = std::stoi(m[1]);
  const double wall_s = std::stod(m[2]), clock_s = std::stod(m[3]), duration_s = std::stod(m[4]);
  EXPECT_NEAR(duration_s, 1.6, 1e-3);
  EXPECT_EQ(clock_s, duration_s) << "the last frame is drawn at the end of playback";
  // Playback runs on the (null device's) wall clock: it cannot end sooner than
  // the audio lasts. Frames: at least a couple per second of audio even on a loaded
  // machine with a software rasteriser.
  EXPECT_GE(wall_s, duration_s - 0.05);
  EXPECT_GE(drawn, 3);

  const render::Image img = render::readImage(shot);
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);
  const uint8_t backdrop[3] = {168, 178, 192};  // docs/render.md "backdrop"
  const auto face = render::foregroundBounds(img.rgba, img.width, img.height, backdrop, 6);
  ASSERT_TRUE(face.has_value()) << "the last frame is only backdrop";
  EXPECT_GT(face->width, img.width / 4);
  EXPECT_GT(face->height, img.height / 2);
}

}  // namespace
}  // namespace fala::test
