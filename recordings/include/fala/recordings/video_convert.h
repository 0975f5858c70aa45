// Bringing a camera's video to the protocol's frame size and rate
// (docs/recordings.md "Video"): a centred crop to the target's aspect ratio,
// then one scaling (FFmpeg's libswscale, bicubic) to the target size; output
// frame k at k / fps shows the latest source frame whose time is ≤ k / fps
// (the rule the stimulus builder uses for recorded video). Never silent: the
// plan says what is done, and prepare prints it.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

struct SwsContext;  // libswscale

namespace fala::recordings {

/// What conversion a source size needs. Coordinates in source pixels, (0, 0) the top-left corner.
struct ConversionPlan {
  int sourceWidth = 0, sourceHeight = 0;
  int cropX = 0, cropY = 0, cropWidth = 0, cropHeight = 0;  ///< the kept rectangle
  int targetWidth = 0, targetHeight = 0;
  bool cropped() const { return cropWidth != sourceWidth || cropHeight != sourceHeight; }
  bool scaled() const { return cropWidth != targetWidth || cropHeight != targetHeight; }
  /// > 1 when the crop is enlarged (the picture is then softer than the camera's).
  double scale() const { return static_cast<double>(targetWidth) / cropWidth; }
  /// E.g. "1920x1080 cropped to 1440x1080 at (240, 0), scaled ×0.444 to 640x480".
  std::string describe() const;
};

/// The centred crop of `source` to the aspect ratio of `target` (the larger
/// rectangle of that ratio that fits, rounded to whole pixels), then a scale
/// to the target. std::invalid_argument for sizes < 1.
ConversionPlan planConversion(int sourceWidth, int sourceHeight, int targetWidth, int targetHeight);

/// Converts RGBA frames by a plan (one swscale context, reused).
class FrameConverter {
 public:
  explicit FrameConverter(const ConversionPlan& plan);
  ~FrameConverter();
  FrameConverter(const FrameConverter&) = delete;
  FrameConverter& operator=(const FrameConverter&) = delete;
  /// `rgba`: sourceWidth × sourceHeight × 4 bytes, top row first; the result
  /// targetWidth × targetHeight × 4 bytes.
  std::vector<uint8_t> convert(std::span<const uint8_t> rgba);

 private:
  ConversionPlan plan_;
  ::SwsContext* context_ = nullptr;
};

}  // namespace fala::recordings
