// PNG output (atomic, round-trips exactly) and the image measures the face tests rely on.
#include "fala/render/image.h"

#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/render/image_measures.h"

#include "support/test_support.h"

namespace fala::render {
namespace {

Image gradient(int w, int h) {
  Image img{w, h, std::vector<uint8_t>(static_cast<size_t>(w) * h * 4)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = img.rgba.data() + (static_cast<size_t>(y) * w + x) * 4;
      p[0] = static_cast<uint8_t>(x * 7), p[1] = static_cast<uint8_t>(y * 5),
      p[2] = static_cast<uint8_t>(x ^ y);
      p[3] = static_cast<uint8_t>(255 - x);
    }
  return img;
}

TEST(ImageIo, PngRoundTripsExactlyAndLeavesNoTemporary) {
  const auto dir = fala::test::scratchDir("render_png");
  const Image img = gradient(37, 21);  // odd sizes: no row padding assumptions
  writePng(dir / "frame.png", img);
  const Image back = readImage(dir / "frame.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgba, img.rgba);
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1u);
}

TEST(ImageIo, BadPixelsOrPathsAreErrorsWithNoOutput) {
  const auto dir = fala::test::scratchDir("render_png_bad");
  EXPECT_THROW(writePng(dir / "short.png", std::vector<uint8_t>(10), 4, 4), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "short.png"));
  const Image img = gradient(4, 4);
  EXPECT_ANY_THROW(writePng(dir / "no" / "such" / "folder" / "x.png", img));
  fala::test::writeText(dir / "not.png", "this is not a PNG");
  EXPECT_THROW(readImage(dir / "not.png"), InputError);
  EXPECT_THROW(readImage(dir / "missing.png"), InputError);
}

TEST(ImageMeasures, DarkAreaFractionCountsInsideTheRegionOnly) {
  // 10 x 10 white with a 4 x 2 black patch at (3, 5).
  Image img{10, 10, std::vector<uint8_t>(400, 255)};
  for (int y = 5; y < 7; ++y)
    for (int x = 3; x < 7; ++x)
      for (int c = 0; c < 3; ++c) img.rgba[(y * 10 + x) * 4 + c] = 10;
  EXPECT_DOUBLE_EQ(darkAreaFraction(img.rgba, 10, 10, {0, 0, 10, 10}), 8.0 / 100.0);
  EXPECT_DOUBLE_EQ(darkAreaFraction(img.rgba, 10, 10, {3, 5, 4, 2}), 1.0);
  EXPECT_DOUBLE_EQ(darkAreaFraction(img.rgba, 10, 10, {0, 0, 10, 5}), 0.0);
  EXPECT_DOUBLE_EQ(darkAreaFraction(img.rgba, 10, 10, {5, 5, 100, 100}), 4.0 / 25.0)
      << "clipped to the image";
  EXPECT_DOUBLE_EQ(darkAreaFraction(img.rgba, 10, 10, {20, 20, 5, 5}), 0.0) << "outside: empty";
  EXPECT_EQ(darkPixelCount(img.rgba, 10, 10, {0, 0, 10, 10}, 5.0f), 0u) << "threshold is strict on luma";
  EXPECT_THROW(darkAreaFraction(std::vector<uint8_t>(12), 10, 10, {0, 0, 1, 1}), std::invalid_argument);
}

TEST(ImageMeasures, ForegroundBoundsAndDifferences) {
  Image img{8, 6, std::vector<uint8_t>(8 * 6 * 4, 0)};
  const uint8_t bg[3] = {0, 0, 0};
  EXPECT_FALSE(foregroundBounds(img.rgba, 8, 6, bg).has_value());
  Image other = img;
  other.rgba[(2 * 8 + 5) * 4 + 1] = 200;
  other.rgba[(4 * 8 + 1) * 4 + 0] = 3;  // exactly 3 > tolerance 2
  const auto b = foregroundBounds(other.rgba, 8, 6, bg);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->x, 1);
  EXPECT_EQ(b->y, 2);
  EXPECT_EQ(b->width, 5);
  EXPECT_EQ(b->height, 3);
  EXPECT_EQ(differingPixelCount(img.rgba, other.rgba), 2u);
  EXPECT_NEAR(meanLuma(other.rgba, 8, 6, {5, 2, 1, 1}), 0.7152 * 200, 1e-3);
}

}  // namespace
}  // namespace fala::render
