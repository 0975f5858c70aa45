#include "ffv1_encoder.h"

#include <stdexcept>
#include <string>

namespace fala::media::detail {
namespace {

static_assert(AV_PIX_FMT_0RGB32 == AV_PIX_FMT_BGR0, "the RGBA shuffles assume a little-endian machine");

/// RGBA8 row → bgr0 row (bytes B, G, R, 0).
void rgbaToBgr0(const uint8_t* src, uint8_t* dst, int width) {
  for (int x = 0; x < width; ++x, src += 4, dst += 4) {
    dst[0] = src[2];
    dst[1] = src[1];
    dst[2] = src[0];
    dst[3] = 0;
  }
}

}  // namespace

void checkVideoFormat(const VideoFormat& format) {
  if (format.width < 1 || format.height < 1) throw std::invalid_argument("clip width and height must be ≥ 1");
  if (format.fps.num < 1 || format.fps.den < 1)
    throw std::invalid_argument("clip frame rate must be positive");
}

Ffv1Encoder::Ffv1Encoder(const VideoFormat& format, bool globalHeader) : format_(format) {
  checkVideoFormat(format);
  const bool zmbv = format.codec == VideoCodec::Zmbv;
  const AVCodec* codec = avcodec_find_encoder(zmbv ? AV_CODEC_ID_ZMBV : AV_CODEC_ID_FFV1);
  if (!codec) throw SystemError(zmbv ? "this FFmpeg has no ZMBV encoder" : "this FFmpeg has no FFV1 encoder");
  enc_.reset(avcodec_alloc_context3(codec));
  AVCodecContext* c = enc_.get();
  c->width = format.width;
  c->height = format.height;
  c->pix_fmt =
      AV_PIX_FMT_0RGB32;  // lossless RGB (bgr0 bytes); FFV1 codes it with a reversible colour transform
  c->time_base = AVRational{format.fps.den, format.fps.num};  // 1/fps: frame k has pts k
  c->framerate = AVRational{format.fps.num, format.fps.den};
  if (zmbv) {
    // One key frame, then XOR deltas against the previous frame: a still's
    // repeats are empty deltas. ZMBV's key-frame interval is keyint_min.
    c->gop_size = c->keyint_min = 1 << 30;
  } else {
    c->gop_size = 1;  // every frame a key frame: each is coded on its own
    c->level = 3;     // FFV1 version 3: slices, hence slice threads
    c->slices = format.slices;
    c->thread_count = format.threads;
    c->thread_type = FF_THREAD_SLICE;
  }
  if (globalHeader) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  c->flags |= AV_CODEC_FLAG_BITEXACT;  // reproducible files: no encoder version string in the tags
  ff::check(avcodec_open2(c, codec, nullptr), "cannot open the FFV1 encoder");
  frame_ = ff::allocFrame();
  frame_->format = c->pix_fmt;
  frame_->width = c->width;
  frame_->height = c->height;
  ff::check(av_frame_get_buffer(frame_.get(), 0), "video frame buffer");
}

void Ffv1Encoder::encode(std::span<const uint8_t> rgba, RowOrder order, int64_t pts,
                         const std::function<void(AVPacket*)>& sink) {
  const int w = format_.width, h = format_.height;
  if (rgba.size() != static_cast<size_t>(w) * h * 4) {
    throw std::invalid_argument("video frame is " + std::to_string(rgba.size()) + " bytes, expected " +
                                std::to_string(static_cast<size_t>(w) * h * 4) + " (RGBA8, " +
                                std::to_string(w) + "x" + std::to_string(h) + ")");
  }
  ff::check(av_frame_make_writable(frame_.get()), "video frame buffer");
  for (int y = 0; y < h; ++y) {
    const int srcRow = order == RowOrder::TopFirst ? y : h - 1 - y;
    rgbaToBgr0(rgba.data() + static_cast<size_t>(srcRow) * w * 4, frame_->data[0] + y * frame_->linesize[0],
               w);
  }
  frame_->pts = pts;
  ff::check(avcodec_send_frame(enc_.get(), frame_.get()), "FFV1 encoding");
  drain(sink);
}

void Ffv1Encoder::encodeAgain(int64_t pts, const std::function<void(AVPacket*)>& sink) {
  frame_->pts = pts;  // the pixels of the last encode() are still in frame_
  ff::check(avcodec_send_frame(enc_.get(), frame_.get()), "video encoding");
  drain(sink);
}

void Ffv1Encoder::flush(const std::function<void(AVPacket*)>& sink) {
  ff::check(avcodec_send_frame(enc_.get(), nullptr), "FFV1 flush");
  drain(sink);
}

void Ffv1Encoder::drain(const std::function<void(AVPacket*)>& sink) {
  for (;;) {
    const int r = avcodec_receive_packet(enc_.get(), packet_.get());
    if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
    ff::check(r, "FFV1 encoding failed");
    sink(packet_.get());
    av_packet_unref(packet_.get());
  }
}

}  // namespace fala::media::detail
