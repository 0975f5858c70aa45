// Reading clips: stream facts, video frames as RGBA8 with their times, and
// the audio samples exactly as stored.
//
// Any file FFmpeg demuxes can be read (the stimuli's real-video recordings,
// too); fala's own clips (clip.h) decode losslessly. Frame times: frame k is
// the k-th decoded frame (0-based); its pts_s is the container's timestamp,
// snapped to exactly k / fps when it lies within half a container tick of it
// (Matroska stores whole milliseconds: see docs/media.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fala/media/audio.h"
#include "fala/media/clip.h"

namespace fala::media {

/// What a clip holds, known after opening (the video packets are counted).
struct ClipInfo {
  int width = 0;
  int height = 0;
  FrameRate fps;           ///< the video stream's average frame rate
  int64_t frameCount = 0;  ///< video packets in the file
  std::string videoCodec;  ///< FFmpeg codec name, e.g. "ffv1"
  bool hasAudio = false;
  int sampleRate = 0;
  int channels = 0;
  SampleEncoding encoding = SampleEncoding::Pcm16;  ///< of the decoded audio
  std::string audioCodec;                           ///< e.g. "pcm_s24le"
  int64_t audioFrames = 0;  ///< sample frames, when the container states them (else 0)
};

/// One decoded video frame.
struct VideoFrame {
  int64_t index = 0;   ///< k: 0 for the first frame of the clip
  double pts_s = 0.0;  ///< presentation time (k / fps for fala's clips)
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  ///< width × height × 4 bytes, top row first, alpha 255
};

/// Decodes one clip. Opening throws InputError naming the file when it is
/// missing, not a media file, or has no video stream. Not thread-safe.
class ClipReader {
 public:
  explicit ClipReader(const std::filesystem::path& path);
  ~ClipReader();
  ClipReader(const ClipReader&) = delete;
  ClipReader& operator=(const ClipReader&) = delete;

  const ClipInfo& info() const;
  /// Decodes the next video frame into `frame` (its buffer is reused).
  /// Returns false after the last frame. A corrupt stream throws InputError.
  bool nextFrame(VideoFrame& frame);
  /// Decodes the whole audio stream (from the start, independently of
  /// nextFrame) in its stored encoding. Throws InputError without audio.
  AudioBuffer readAudio();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fala::media
