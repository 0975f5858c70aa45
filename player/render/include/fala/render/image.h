// 8-bit RGBA frames (row 0 at the top) and their PNG files (OpenImageIO).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace fala::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  ///< width*height*4 bytes, row-major, row 0 at the top

  const uint8_t* pixel(int x, int y) const { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
};

/// Writes an RGBA8 image as PNG, atomically (temporary name, then rename).
/// Throws InputError when rgba.size() != width*height*4, SystemError on I/O.
void writePng(const std::filesystem::path& path, std::span<const uint8_t> rgba, int width, int height);
inline void writePng(const std::filesystem::path& path, const Image& image) {
  writePng(path, image.rgba, image.width, image.height);
}

/// Reads any image OpenImageIO reads as RGBA8 (grey and RGB expanded, alpha
/// 255 when absent). Throws InputError naming the file when unreadable.
Image readImage(const std::filesystem::path& path);

}  // namespace fala::render
