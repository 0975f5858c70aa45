// Private: the FFV1 encoder with the clip settings of docs/media.md (bgr0,
// version 3, every frame a key frame, slices), shared by ClipWriter (frames
// encoded straight into a file) and VideoEncoder (packets kept for reuse), so
// that both give the same packets for the same frames.
#pragma once

#include <cstdint>
#include <functional>
#include <span>

#include "fala/media/clip.h"

#include "ffmpeg_util.h"

namespace fala::media::detail {

/// Refuses an unusable format (std::invalid_argument): size < 1 or fps ≤ 0.
void checkVideoFormat(const VideoFormat& format);

class Ffv1Encoder {
 public:
  /// `globalHeader`: the container wants the codec configuration in the
  /// stream header (Matroska, QuickTime) rather than in the bitstream.
  Ffv1Encoder(const VideoFormat& format, bool globalHeader);

  /// Encodes one RGBA8 frame (width × height × 4 bytes) with presentation
  /// index `pts` (time base 1/fps) and hands every packet the encoder has
  /// ready to `sink`, which may take its contents (av_packet_move_ref).
  void encode(std::span<const uint8_t> rgba, RowOrder order, int64_t pts,
              const std::function<void(AVPacket*)>& sink);
  /// Encodes the last frame's pixels again as frame `pts` (for an inter-frame
  /// codec, where repeating the packet would not do: ZMBV).
  void encodeAgain(int64_t pts, const std::function<void(AVPacket*)>& sink);
  /// Whether a repeated frame can reuse the last packet (every frame a key frame: FFV1).
  bool intraOnly() const { return format_.codec == VideoCodec::Ffv1; }
  /// Drains the encoder at the end of the stream.
  void flush(const std::function<void(AVPacket*)>& sink);

  AVCodecContext* context() const { return enc_.get(); }
  /// 1/fps: frame k has pts k.
  AVRational timeBase() const { return enc_->time_base; }

 private:
  void drain(const std::function<void(AVPacket*)>& sink);

  VideoFormat format_;
  ff::CodecContextPtr enc_;
  ff::FramePtr frame_;
  ff::PacketPtr packet_ = ff::allocPacket();
};

}  // namespace fala::media::detail
