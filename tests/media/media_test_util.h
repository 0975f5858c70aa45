// Helpers shared by the media tests: synthetic frames and audio, clip writing.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

#include "fala/media/audio.h"
#include "fala/media/clip.h"

namespace fala::media::test_util {

constexpr int kW = 64, kH = 48;  // small frames keep the suite fast; the bench uses 640×480

/// Frame k's pixels encode k, x and y, so a swapped, shifted or lossy frame shows.
inline std::vector<uint8_t> syntheticFrame(int64_t k, int w = kW, int h = kH) {
  std::vector<uint8_t> rgba(static_cast<size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &rgba[(static_cast<size_t>(y) * w + x) * 4];
      p[0] = static_cast<uint8_t>(k);
      p[1] = static_cast<uint8_t>((k >> 8) ^ (x * 7));
      p[2] = static_cast<uint8_t>(y * 5 + x * x + k * 3);
      p[3] = 255;
    }
  }
  return rgba;
}

/// Uniform noise in [-1, 1), quantised to `e`.
inline AudioBuffer noiseAudio(double seconds, int rate, int channels, SampleEncoding e, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(static_cast<size_t>(std::llround(seconds * rate)) * channels);
  for (auto& x : v) x = u(rng);
  return fromDouble(v, rate, channels, e);
}

/// Writes a clip of synthetic frames covering `audio`.
inline void writeClip(const std::filesystem::path& path, const VideoFormat& v, const AudioBuffer& audio) {
  ClipWriter writer(path, v, audio);
  for (int64_t k = 0; k < writer.framesExpected(); ++k)
    writer.writeFrame(syntheticFrame(k, v.width, v.height));
  writer.finish();
}

}  // namespace fala::media::test_util
