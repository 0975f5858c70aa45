#include "fala/render/image_measures.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace fala::render {
namespace {

void checkImage(std::span<const uint8_t> rgba, int width, int height) {
  if (width < 0 || height < 0 || rgba.size() != static_cast<size_t>(width) * height * 4) {
    throw std::invalid_argument("image_measures: rgba must hold width*height*4 bytes");
  }
}

PixelRect clip(PixelRect r, int width, int height) {
  const int x0 = std::clamp(r.x, 0, width), y0 = std::clamp(r.y, 0, height);
  const int x1 = std::clamp(r.x + std::max(r.width, 0), 0, width);
  const int y1 = std::clamp(r.y + std::max(r.height, 0), 0, height);
  return {x0, y0, x1 - x0, y1 - y0};
}

template <typename F>
void forEachPixel(std::span<const uint8_t> rgba, int width, PixelRect r, F&& f) {
  for (int y = r.y; y < r.y + r.height; ++y) {
    const uint8_t* row = rgba.data() + static_cast<size_t>(y) * width * 4;
    for (int x = r.x; x < r.x + r.width; ++x) f(row + static_cast<size_t>(x) * 4);
  }
}

}  // namespace

float luma(const uint8_t* p) {
  return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
}

size_t darkPixelCount(std::span<const uint8_t> rgba, int width, int height, PixelRect region,
                      float threshold) {
  checkImage(rgba, width, height);
  size_t n = 0;
  forEachPixel(rgba, width, clip(region, width, height), [&](const uint8_t* p) { n += luma(p) < threshold; });
  return n;
}

double darkAreaFraction(std::span<const uint8_t> rgba, int width, int height, PixelRect region,
                        float threshold) {
  const PixelRect r = clip(region, width, height);
  const size_t area = static_cast<size_t>(r.width) * r.height;
  if (area == 0) {
    checkImage(rgba, width, height);
    return 0.0;
  }
  return static_cast<double>(darkPixelCount(rgba, width, height, r, threshold)) / static_cast<double>(area);
}

double meanLuma(std::span<const uint8_t> rgba, int width, int height, PixelRect region) {
  checkImage(rgba, width, height);
  const PixelRect r = clip(region, width, height);
  double sum = 0.0;
  forEachPixel(rgba, width, r, [&](const uint8_t* p) { sum += luma(p); });
  const size_t area = static_cast<size_t>(r.width) * r.height;
  return area == 0 ? 0.0 : sum / static_cast<double>(area);
}

std::optional<PixelRect> foregroundBounds(std::span<const uint8_t> rgba, int width, int height,
                                          const uint8_t background[3], int tolerance) {
  checkImage(rgba, width, height);
  int x0 = width, y0 = height, x1 = -1, y1 = -1;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const uint8_t* p = rgba.data() + (static_cast<size_t>(y) * width + x) * 4;
      const bool differs = std::abs(p[0] - background[0]) > tolerance ||
                           std::abs(p[1] - background[1]) > tolerance ||
                           std::abs(p[2] - background[2]) > tolerance;
      if (!differs) continue;
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) return std::nullopt;
  return PixelRect{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

size_t differingPixelCount(std::span<const uint8_t> a, std::span<const uint8_t> b) {
  if (a.size() != b.size() || a.size() % 4 != 0) {
    throw std::invalid_argument("differingPixelCount: images of the same RGBA8 size");
  }
  size_t n = 0;
  for (size_t i = 0; i < a.size(); i += 4)
    n += a[i] != b[i] || a[i + 1] != b[i + 1] || a[i + 2] != b[i + 2] || a[i + 3] != b[i + 3];
  return n;
}

}  // namespace fala::render
