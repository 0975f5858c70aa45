// EncodedVideo and VideoEncoder: FFV1 packets made once, muxed by ClipWriter.
#include "fala/media/encoded_video.h"

#include <stdexcept>

#include "encoded_video_impl.h"
#include "ffv1_encoder.h"

namespace fala::media {

namespace {

std::shared_ptr<const EncodedVideo::Impl> emptyVideo() {
  static const auto empty = std::make_shared<const EncodedVideo::Impl>();
  return empty;
}

}  // namespace

EncodedVideo::EncodedVideo() : impl_(emptyVideo()) {}
EncodedVideo::~EncodedVideo() = default;
EncodedVideo::EncodedVideo(const EncodedVideo&) = default;
EncodedVideo& EncodedVideo::operator=(const EncodedVideo&) = default;

const VideoFormat& EncodedVideo::format() const {
  return impl_->format;
}
int64_t EncodedVideo::frames() const {
  return static_cast<int64_t>(impl_->packets.size());
}
int64_t EncodedVideo::bytes() const {
  return impl_->bytes;
}

struct VideoEncoder::Impl {
  // Matroska and QuickTime, the containers ClipWriter writes, both keep the
  // codec configuration in the stream header.
  explicit Impl(const VideoFormat& format)
      : encoder(format, true), video(std::make_shared<EncodedVideo::Impl>()) {
    video->format = format;
    video->timeBase = encoder.timeBase();
  }
  detail::Ffv1Encoder encoder;
  std::shared_ptr<EncodedVideo::Impl> video;
  int64_t framesWritten = 0;
  bool finished = false;

  void keep(AVPacket* p) {
    ff::PacketPtr kept = ff::allocPacket();
    av_packet_move_ref(kept.get(), p);
    video->bytes += kept->size;
    video->packets.push_back(std::move(kept));
  }
};

VideoEncoder::VideoEncoder(const VideoFormat& format) : impl_(std::make_unique<Impl>(format)) {}
VideoEncoder::~VideoEncoder() = default;

void VideoEncoder::writeFrame(std::span<const uint8_t> rgba, RowOrder order) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("VideoEncoder: writeFrame after finish");
  m.encoder.encode(rgba, order, m.framesWritten, [&m](AVPacket* p) { m.keep(p); });
  ++m.framesWritten;
}

void VideoEncoder::repeatFrame() {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("VideoEncoder: repeatFrame after finish");
  if (m.framesWritten == 0) throw std::logic_error("VideoEncoder: repeatFrame needs a frame to repeat");
  if (!m.encoder.intraOnly()) {  // ZMBV: an empty delta frame
    m.encoder.encodeAgain(m.framesWritten, [&m](AVPacket* p) { m.keep(p); });
    ++m.framesWritten;
    return;
  }
  // The encoder has no delay (intra-only, slice threads): frame k − 1's packet is out already.
  if (static_cast<int64_t>(m.video->packets.size()) != m.framesWritten)
    throw std::logic_error("VideoEncoder: the previous frame's packet is not ready");
  ff::PacketPtr copy = ff::allocPacket();
  ff::check(av_packet_ref(copy.get(), m.video->packets.back().get()), "packet reference");
  copy->pts = copy->dts = m.framesWritten;  // time base 1/fps
  m.video->bytes += copy->size;
  m.video->packets.push_back(std::move(copy));
  ++m.framesWritten;
}

int64_t VideoEncoder::framesWritten() const {
  return impl_->framesWritten;
}

EncodedVideo VideoEncoder::finish() {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("VideoEncoder: finish called twice");
  m.encoder.flush([&m](AVPacket* p) { m.keep(p); });
  if (static_cast<int64_t>(m.video->packets.size()) != m.framesWritten)
    throw SystemError("FFV1 gave " + std::to_string(m.video->packets.size()) + " packets for " +
                      std::to_string(m.framesWritten) + " frames");
  m.video->parameters.reset(avcodec_parameters_alloc());
  if (!m.video->parameters) throw SystemError("FFmpeg: out of memory (codec parameters)");
  ff::check(avcodec_parameters_from_context(m.video->parameters.get(), m.encoder.context()),
            "FFV1 parameters");
  m.finished = true;
  EncodedVideo out;
  out.impl_ = std::move(m.video);
  return out;
}

}  // namespace fala::media
