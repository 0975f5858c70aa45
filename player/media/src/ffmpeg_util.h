// Private helpers over the FFmpeg C API: owning pointers and error text.
#pragma once

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
}

#include <memory>
#include <string>

#include "fala/core/error.h"

namespace fala::media::ff {

struct CodecContextFree {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameFree {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFree {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
/// An input format context (avformat_open_input / avformat_close_input).
struct InputFree {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextFree>;
using FramePtr = std::unique_ptr<AVFrame, FrameFree>;
using PacketPtr = std::unique_ptr<AVPacket, PacketFree>;
using InputPtr = std::unique_ptr<AVFormatContext, InputFree>;

inline std::string errorText(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

/// Throws SystemError("<what>: <FFmpeg's message>") when `code` < 0.
inline int check(int code, const std::string& what) {
  if (code < 0) throw SystemError(what + ": " + errorText(code));
  return code;
}

inline FramePtr allocFrame() {
  FramePtr f(av_frame_alloc());
  if (!f) throw SystemError("FFmpeg: out of memory (frame)");
  return f;
}

inline PacketPtr allocPacket() {
  PacketPtr p(av_packet_alloc());
  if (!p) throw SystemError("FFmpeg: out of memory (packet)");
  return p;
}

}  // namespace fala::media::ff
