// Video encoded once, muxed many times: the FFV1 stream of a clip kept in
// memory as packets, so that clips which share their pictures and differ in
// their audio (one per SNR of a stimulus) are muxed from the same packets
// instead of encoding the same frames again (docs/media.md "Encode once").
//
//   VideoEncoder encoder(format);
//   for (…) encoder.writeFrame(rgba);      // or repeatFrame() for the same pixels again
//   const EncodedVideo video = encoder.finish();
//   for (…) ClipWriter(path, video, audio).finish();
//
// The packets are exactly those ClipWriter's own encoder makes for the same
// frames (same encoder, same settings), so a clip muxed from them holds the
// same video packets, timestamps and decoded pixels as one encoded directly.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "fala/media/clip.h"

namespace fala::media {

/// An FFV1 stream of frames 0 … frames()−1 (frame k at k / fps), immutable.
/// Copies share the packets; it may be muxed from several threads at once.
class EncodedVideo {
 public:
  EncodedVideo();  ///< no frames
  ~EncodedVideo();
  EncodedVideo(const EncodedVideo&);
  EncodedVideo& operator=(const EncodedVideo&);

  const VideoFormat& format() const;
  int64_t frames() const;
  /// Total size of the packets in bytes (the video stream's share of each clip).
  int64_t bytes() const;

  struct Impl;  ///< FFmpeg state, private to fala_media

 private:
  friend class VideoEncoder;
  friend class ClipWriter;
  std::shared_ptr<const Impl> impl_;
};

/// Encodes frames into an EncodedVideo with ClipWriter's settings (FFV1
/// version 3, bgr0, every frame a key frame). Not thread-safe: one thread writes.
class VideoEncoder {
 public:
  /// Throws std::invalid_argument for an unusable format (width, height ≥ 1; fps > 0).
  explicit VideoEncoder(const VideoFormat& format);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Appends frame k = framesWritten(): width × height × 4 bytes of RGBA8.
  void writeFrame(std::span<const uint8_t> rgba, RowOrder order = RowOrder::TopFirst);
  /// Appends frame k showing exactly the pixels of frame k − 1, without
  /// encoding them again: every FFV1 frame here is a key frame coded on its
  /// own, so the same pixels give the same bytes, and frame k − 1's packet is
  /// reused with the timestamp of frame k (test EncodedVideo.RepeatedFrame…).
  /// std::logic_error before the first frame.
  void repeatFrame();
  int64_t framesWritten() const;

  /// Flushes the encoder; the encoder takes no more frames afterwards.
  EncodedVideo finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fala::media
