// ClipReader: demux + decode with the FFmpeg libraries.
#include "fala/media/clip_reader.h"

#include <cmath>
#include <cstring>
#include <string>

#include "ffmpeg_util.h"

extern "C" {
#include <libavutil/imgutils.h>
#include <libswscale/swscale.h>
}

namespace fala::media {
namespace fs = std::filesystem;

namespace {

struct SwsFree {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

ff::InputPtr openInput(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError({path.string()}, "clip not found");
  if (fs::is_directory(path, ec)) throw InputError({path.string()}, "expected a clip file, found a folder");
  AVFormatContext* raw = nullptr;
  const int r = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (r < 0)
    throw InputError({path.string()}, "not a readable media file (FFmpeg: " + ff::errorText(r) + ")");
  ff::InputPtr in(raw);
  const int s = avformat_find_stream_info(in.get(), nullptr);
  if (s < 0) throw InputError({path.string()}, "cannot read the streams (FFmpeg: " + ff::errorText(s) + ")");
  return in;
}

ff::CodecContextPtr openDecoder(const AVStream* stream, const fs::path& path) {
  const AVCodec* codec = avcodec_find_decoder(stream->codecpar->codec_id);
  if (!codec) {
    throw InputError({path.string()},
                     std::string("no decoder for codec ") + avcodec_get_name(stream->codecpar->codec_id));
  }
  ff::CodecContextPtr c(avcodec_alloc_context3(codec));
  if (!c) throw SystemError("FFmpeg: out of memory (decoder)");
  ff::check(avcodec_parameters_to_context(c.get(), stream->codecpar), "decoder parameters");
  c->thread_count = 2;  // FFV1 decodes its slices in parallel
  c->pkt_timebase = stream->time_base;
  const int r = avcodec_open2(c.get(), codec, nullptr);
  if (r < 0) throw InputError({path.string()}, "cannot open the decoder (FFmpeg: " + ff::errorText(r) + ")");
  return c;
}

/// The encoding that holds a decoder's samples exactly.
SampleEncoding encodingOf(const AVCodecContext* c, const fs::path& path) {
  switch (av_get_packed_sample_fmt(c->sample_fmt)) {
    case AV_SAMPLE_FMT_U8:
    case AV_SAMPLE_FMT_S16:
      return SampleEncoding::Pcm16;
    case AV_SAMPLE_FMT_S32:
      return c->bits_per_raw_sample == 24 ? SampleEncoding::Pcm24 : SampleEncoding::Pcm32;
    case AV_SAMPLE_FMT_FLT:
      return SampleEncoding::Float32;
    case AV_SAMPLE_FMT_DBL:
      return SampleEncoding::Float64;
    default: {
      const char* name = av_get_sample_fmt_name(c->sample_fmt);
      throw InputError({path.string()},
                       std::string("unsupported audio sample format ") + (name ? name : "?"));
    }
  }
}

/// Exact fps: fala's own tag when present (Matroska's DefaultDuration is in
/// whole nanoseconds), else the stream's average rate.
FrameRate frameRateOf(const AVStream* s) {
  if (const AVDictionaryEntry* tag = av_dict_get(s->metadata, "FALA_FPS", nullptr, 0)) {
    int num = 0, den = 0;
    if (std::sscanf(tag->value, "%d/%d", &num, &den) == 2 && num > 0 && den > 0) return {num, den};
  }
  AVRational r = s->avg_frame_rate.num > 0 ? s->avg_frame_rate : s->r_frame_rate;
  if (r.num <= 0 || r.den <= 0) return {};
  if (r.den > 1001) return FrameRate::fromDouble(av_q2d(r));
  return {r.num, r.den};
}

/// Appends a decoded audio frame (packed or planar) to `out` as left-justified int32 / double.
void appendSamples(const AVFrame* f, AudioBuffer& out) {
  const int ch = f->ch_layout.nb_channels;
  const AVSampleFormat fmt = static_cast<AVSampleFormat>(f->format);
  const bool planar = av_sample_fmt_is_planar(fmt);
  const AVSampleFormat packed = av_get_packed_sample_fmt(fmt);
  for (int i = 0; i < f->nb_samples; ++i) {
    for (int c = 0; c < ch; ++c) {
      const uint8_t* base = planar ? f->extended_data[c] : f->extended_data[0];
      const size_t idx = planar ? static_cast<size_t>(i) : static_cast<size_t>(i) * ch + c;
      switch (packed) {
        case AV_SAMPLE_FMT_U8:
          out.pcm.push_back(static_cast<int32_t>((static_cast<uint32_t>(base[idx]) - 128u) << 24));
          break;
        case AV_SAMPLE_FMT_S16:
          out.pcm.push_back(
              static_cast<int32_t>(static_cast<uint32_t>(reinterpret_cast<const int16_t*>(base)[idx]) << 16));
          break;
        case AV_SAMPLE_FMT_S32:
          out.pcm.push_back(reinterpret_cast<const int32_t*>(base)[idx]);
          break;
        case AV_SAMPLE_FMT_FLT:
          out.fp.push_back(reinterpret_cast<const float*>(base)[idx]);
          break;
        case AV_SAMPLE_FMT_DBL:
          out.fp.push_back(reinterpret_cast<const double*>(base)[idx]);
          break;
        default:
          break;  // refused by encodingOf
      }
    }
  }
}

}  // namespace

struct ClipReader::Impl {
  fs::path path;
  ClipInfo info;
  ff::InputPtr in;
  int videoIndex = -1;
  int audioIndex = -1;
  ff::CodecContextPtr vdec;
  ff::PacketPtr packet = ff::allocPacket();
  ff::FramePtr frame = ff::allocFrame();
  std::unique_ptr<SwsContext, SwsFree> sws;
  int64_t nextIndex = 0;
  bool flushed = false;  // the end-of-stream packet was sent
  bool ended = false;

  void countPackets() {
    ff::InputPtr scan = openInput(path);
    const AVStream* a = audioIndex >= 0 ? scan->streams[audioIndex] : nullptr;
    const int bytesPerFrame =
        a ? av_get_bits_per_sample(a->codecpar->codec_id) / 8 * a->codecpar->ch_layout.nb_channels : 0;
    ff::PacketPtr p = ff::allocPacket();
    while (av_read_frame(scan.get(), p.get()) >= 0) {
      if (p->stream_index == videoIndex) ++info.frameCount;
      if (p->stream_index == audioIndex && bytesPerFrame > 0) info.audioFrames += p->size / bytesPerFrame;
      av_packet_unref(p.get());
    }
  }

  void describeAudio() {
    const AVStream* s = in->streams[audioIndex];
    ff::CodecContextPtr adec = openDecoder(s, path);
    info.hasAudio = true;
    info.sampleRate = adec->sample_rate;
    info.channels = adec->ch_layout.nb_channels;
    info.encoding = encodingOf(adec.get(), path);
    info.audioCodec = avcodec_get_name(s->codecpar->codec_id);
  }

  /// Container time → seconds, snapped to k / fps within half a tick.
  double ptsOf(int64_t k, int64_t pts) const {
    const double exact = info.fps.frameTime_s(k);
    if (pts == AV_NOPTS_VALUE) return exact;
    const AVRational tb = in->streams[videoIndex]->time_base;
    const double t = static_cast<double>(pts) * tb.num / tb.den;
    const double halfTick = 0.5 * tb.num / tb.den;
    return std::fabs(t - exact) <= halfTick + 1e-9 ? exact : t;
  }

  void toRgba(VideoFrame& out) {
    const int w = frame->width, h = frame->height;
    out.width = w;
    out.height = h;
    out.rgba.resize(static_cast<size_t>(w) * h * 4);
    if (frame->format == AV_PIX_FMT_BGR0 || frame->format == AV_PIX_FMT_BGRA) {
      for (int y = 0; y < h; ++y) {  // bytes B, G, R, X → R, G, B, 255
        const uint8_t* s = frame->data[0] + static_cast<ptrdiff_t>(y) * frame->linesize[0];
        uint8_t* d = out.rgba.data() + static_cast<size_t>(y) * w * 4;
        const bool alpha = frame->format == AV_PIX_FMT_BGRA;
        for (int x = 0; x < w; ++x, s += 4, d += 4) {
          d[0] = s[2];
          d[1] = s[1];
          d[2] = s[0];
          d[3] = alpha ? s[3] : 255;
        }
      }
      return;
    }
    sws.reset(sws_getCachedContext(sws.release(), w, h, static_cast<AVPixelFormat>(frame->format), w, h,
                                   AV_PIX_FMT_RGBA, SWS_BICUBIC, nullptr, nullptr, nullptr));
    if (!sws) throw SystemError("cannot convert the clip's pixel format to RGBA");
    uint8_t* dst[4] = {out.rgba.data(), nullptr, nullptr, nullptr};
    int dstStride[4] = {w * 4, 0, 0, 0};
    sws_scale(sws.get(), frame->data, frame->linesize, 0, h, dst, dstStride);
  }
};

ClipReader::ClipReader(const fs::path& path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.in = openInput(path);
  m.videoIndex = av_find_best_stream(m.in.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (m.videoIndex < 0) throw InputError({path.string()}, "the file has no video stream");
  m.audioIndex = av_find_best_stream(m.in.get(), AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  for (unsigned i = 0; i < m.in->nb_streams; ++i) {
    if (static_cast<int>(i) != m.videoIndex) m.in->streams[i]->discard = AVDISCARD_ALL;
  }
  const AVStream* v = m.in->streams[m.videoIndex];
  m.vdec = openDecoder(v, path);
  m.info.width = v->codecpar->width;
  m.info.height = v->codecpar->height;
  m.info.fps = frameRateOf(v);
  m.info.videoCodec = avcodec_get_name(v->codecpar->codec_id);
  if (m.audioIndex >= 0) m.describeAudio();
  m.countPackets();
}

ClipReader::~ClipReader() = default;

const ClipInfo& ClipReader::info() const {
  return impl_->info;
}

bool ClipReader::nextFrame(VideoFrame& out) {
  Impl& m = *impl_;
  while (!m.ended) {
    const int r = avcodec_receive_frame(m.vdec.get(), m.frame.get());
    if (r == 0) {
      out.index = m.nextIndex++;
      out.pts_s = m.ptsOf(out.index, m.frame->best_effort_timestamp);
      m.toRgba(out);
      av_frame_unref(m.frame.get());
      return true;
    }
    if (r == AVERROR_EOF) {
      m.ended = true;
      break;
    }
    if (r != AVERROR(EAGAIN))
      throw InputError({m.path.string()}, "corrupt video (FFmpeg: " + ff::errorText(r) + ")");
    if (m.flushed) {
      m.ended = true;
      break;
    }
    const int rr = av_read_frame(m.in.get(), m.packet.get());
    if (rr < 0) {  // end of file (or an unreadable tail): drain the decoder
      avcodec_send_packet(m.vdec.get(), nullptr);
      m.flushed = true;
      continue;
    }
    if (m.packet->stream_index == m.videoIndex) {
      const int s = avcodec_send_packet(m.vdec.get(), m.packet.get());
      if (s < 0 && s != AVERROR(EAGAIN)) {
        av_packet_unref(m.packet.get());
        throw InputError({m.path.string()}, "corrupt video packet (FFmpeg: " + ff::errorText(s) + ")");
      }
    }
    av_packet_unref(m.packet.get());
  }
  return false;
}

AudioBuffer ClipReader::readAudio() {
  Impl& m = *impl_;
  if (!m.info.hasAudio) throw InputError({m.path.string()}, "the clip has no audio stream");
  ff::InputPtr in = openInput(m.path);
  const AVStream* s = in->streams[m.audioIndex];
  ff::CodecContextPtr dec = openDecoder(s, m.path);
  AudioBuffer audio;
  audio.sampleRate = m.info.sampleRate;
  audio.channels = m.info.channels;
  audio.encoding = m.info.encoding;
  ff::PacketPtr p = ff::allocPacket();
  ff::FramePtr f = ff::allocFrame();
  auto receiveAll = [&] {
    while (avcodec_receive_frame(dec.get(), f.get()) == 0) {
      if (f->ch_layout.nb_channels != audio.channels) {
        throw InputError({m.path.string()}, "the audio changes its channel count mid-stream");
      }
      appendSamples(f.get(), audio);
      av_frame_unref(f.get());
    }
  };
  while (av_read_frame(in.get(), p.get()) >= 0) {
    if (p->stream_index == m.audioIndex) {
      const int r = avcodec_send_packet(dec.get(), p.get());
      av_packet_unref(p.get());
      if (r < 0)
        throw InputError({m.path.string()}, "corrupt audio packet (FFmpeg: " + ff::errorText(r) + ")");
      receiveAll();
    } else {
      av_packet_unref(p.get());
    }
  }
  avcodec_send_packet(dec.get(), nullptr);
  receiveAll();
  return audio;
}

}  // namespace fala::media
