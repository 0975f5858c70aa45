// Measurements on rendered frames, for tests of the face (mouth aperture as
// dark inner-mouth area, lip contact) and of the renderer. Images are RGBA8,
// row 0 at the top; rectangles are in pixels with (x, y) the top-left corner.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace fala::render {

struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

/// Rec. 709 luma of an 8-bit sRGB pixel on the encoded values, 0..255.
float luma(const uint8_t* rgba);

/// Fraction (0..1) of pixels inside `region` (clipped to the image) whose luma
/// is below `threshold` (0..255). 0 for an empty region. Throws
/// std::invalid_argument when rgba.size() != width*height*4.
double darkAreaFraction(std::span<const uint8_t> rgba, int width, int height, PixelRect region,
                        float threshold = 40.0f);

/// Number of pixels in `region` darker than `threshold` (same rules).
size_t darkPixelCount(std::span<const uint8_t> rgba, int width, int height, PixelRect region,
                      float threshold = 40.0f);

/// Mean luma over `region` (clipped); 0 for an empty region.
double meanLuma(std::span<const uint8_t> rgba, int width, int height, PixelRect region);

/// Smallest rectangle holding every pixel whose RGB differs from `background`
/// by more than `tolerance` in any channel; nullopt when there is none.
std::optional<PixelRect> foregroundBounds(std::span<const uint8_t> rgba, int width, int height,
                                          const uint8_t background[3], int tolerance = 2);

/// Number of pixels whose RGBA differ between two images of the same size.
size_t differingPixelCount(std::span<const uint8_t> a, std::span<const uint8_t> b);

}  // namespace fala::render
