// Crop and scale of camera frames (video_convert.h) with libswscale.
#include "fala/recordings/video_convert.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

extern "C" {
#include <libavutil/pixfmt.h>
#include <libswscale/swscale.h>
}

namespace fala::recordings {

std::string ConversionPlan::describe() const {
  char buffer[256];
  std::string out = std::to_string(sourceWidth) + "x" + std::to_string(sourceHeight);
  if (cropped()) {
    std::snprintf(buffer, sizeof buffer, " cropped to %dx%d at (%d, %d)", cropWidth, cropHeight, cropX,
                  cropY);
    out += buffer;
  }
  if (scaled()) {
    std::snprintf(buffer, sizeof buffer, ", scaled x%.3f to %dx%d%s", scale(), targetWidth, targetHeight,
                  scale() > 1 ? " (ENLARGED: softer than the camera's picture)" : "");
    out += buffer;
  }
  if (!cropped() && !scaled()) out += " kept as is";
  return out;
}

ConversionPlan planConversion(int sw, int sh, int tw, int th) {
  if (sw < 1 || sh < 1 || tw < 1 || th < 1) throw std::invalid_argument("planConversion: sizes must be >= 1");
  ConversionPlan p{sw, sh, 0, 0, sw, sh, tw, th};
  // Compare aspect ratios exactly in integers: sw/sh against tw/th.
  const int64_t lhs = int64_t{sw} * th, rhs = int64_t{tw} * sh;
  if (lhs > rhs) {  // wider than the target: keep the full height
    p.cropWidth = static_cast<int>(std::lround(static_cast<double>(sh) * tw / th));
    p.cropX = (sw - p.cropWidth) / 2;
  } else if (lhs < rhs) {  // taller: keep the full width
    p.cropHeight = static_cast<int>(std::lround(static_cast<double>(sw) * th / tw));
    p.cropY = (sh - p.cropHeight) / 2;
  }
  return p;
}

FrameConverter::FrameConverter(const ConversionPlan& plan) : plan_(plan) {
  if (plan_.scaled()) {
    context_ = sws_getContext(plan_.cropWidth, plan_.cropHeight, AV_PIX_FMT_RGBA, plan_.targetWidth,
                              plan_.targetHeight, AV_PIX_FMT_RGBA, SWS_BICUBIC | SWS_ACCURATE_RND, nullptr,
                              nullptr, nullptr);
    if (!context_) throw std::runtime_error("libswscale could not set up the scaling");
  }
}

FrameConverter::~FrameConverter() {
  sws_freeContext(context_);
}

std::vector<uint8_t> FrameConverter::convert(std::span<const uint8_t> rgba) {
  const size_t sourceStride = static_cast<size_t>(plan_.sourceWidth) * 4;
  if (rgba.size() != sourceStride * static_cast<size_t>(plan_.sourceHeight))
    throw std::invalid_argument("FrameConverter: frame of the wrong size");
  const uint8_t* origin =
      rgba.data() + static_cast<size_t>(plan_.cropY) * sourceStride + static_cast<size_t>(plan_.cropX) * 4;
  const size_t targetStride = static_cast<size_t>(plan_.targetWidth) * 4;
  std::vector<uint8_t> out(targetStride * static_cast<size_t>(plan_.targetHeight));
  if (!context_) {  // crop only
    for (int y = 0; y < plan_.cropHeight; ++y)
      std::copy_n(origin + static_cast<size_t>(y) * sourceStride, targetStride,
                  out.data() + static_cast<size_t>(y) * targetStride);
    return out;
  }
  const uint8_t* src[4] = {origin, nullptr, nullptr, nullptr};
  const int srcStride[4] = {static_cast<int>(sourceStride), 0, 0, 0};
  uint8_t* dst[4] = {out.data(), nullptr, nullptr, nullptr};
  const int dstStride[4] = {static_cast<int>(targetStride), 0, 0, 0};
  sws_scale(context_, src, srcStride, 0, plan_.cropHeight, dst, dstStride);
  return out;
}

}  // namespace fala::recordings
