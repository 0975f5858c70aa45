#include "ffmpeg_probe.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
}

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace fala::test {
namespace {

// bgr0 / rgb0-like packed 4-byte formats and gbrp (planar) to RGBA8.
void toRgba(const AVFrame* f, std::vector<uint8_t>& out) {
  out.resize(static_cast<size_t>(f->width) * f->height * 4);
  for (int y = 0; y < f->height; ++y) {
    for (int x = 0; x < f->width; ++x) {
      uint8_t* o = out.data() + (static_cast<size_t>(y) * f->width + x) * 4;
      if (f->format == AV_PIX_FMT_BGR0 || f->format == AV_PIX_FMT_BGRA) {
        const uint8_t* p = f->data[0] + static_cast<ptrdiff_t>(y) * f->linesize[0] + x * 4;
        o[0] = p[2], o[1] = p[1], o[2] = p[0];
      } else if (f->format == AV_PIX_FMT_GBRP) {
        o[0] = f->data[2][y * f->linesize[2] + x];
        o[1] = f->data[0][y * f->linesize[0] + x];
        o[2] = f->data[1][y * f->linesize[1] + x];
      } else {
        throw std::runtime_error(std::string("unexpected pixel format ") +
                                 av_get_pix_fmt_name(static_cast<AVPixelFormat>(f->format)));
      }
      o[3] = 255;
    }
  }
}

}  // namespace

ProbedClip probeClip(const std::filesystem::path& path, bool keepFrames) {
  ProbedClip r;
  AVFormatContext* in = nullptr;
  if (avformat_open_input(&in, path.c_str(), nullptr, nullptr) < 0)
    throw std::runtime_error("cannot open " + path.string());
  avformat_find_stream_info(in, nullptr);
  const int vi = av_find_best_stream(in, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const int ai = av_find_best_stream(in, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  if (vi < 0) throw std::runtime_error("no video stream");
  const AVStream* vs = in->streams[vi];
  r.videoCodec = avcodec_get_name(vs->codecpar->codec_id);
  r.width = vs->codecpar->width;
  r.height = vs->codecpar->height;
  if (const char* n = av_get_pix_fmt_name(static_cast<AVPixelFormat>(vs->codecpar->format)))
    r.pixelFormat = n;
  if (ai >= 0) {
    r.audioCodec = avcodec_get_name(in->streams[ai]->codecpar->codec_id);
    r.sampleRate = in->streams[ai]->codecpar->sample_rate;
    r.channels = in->streams[ai]->codecpar->ch_layout.nb_channels;
  }
  const AVCodec* codec = avcodec_find_decoder(vs->codecpar->codec_id);
  AVCodecContext* dec = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(dec, vs->codecpar);
  if (avcodec_open2(dec, codec, nullptr) < 0) throw std::runtime_error("cannot open the video decoder");
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto drain = [&] {
    while (avcodec_receive_frame(dec, frame) == 0) {
      ++r.decodedFrames;
      if (keepFrames) toRgba(frame, r.rgba.emplace_back());
      av_frame_unref(frame);
    }
  };
  while (av_read_frame(in, pkt) >= 0) {
    if (pkt->stream_index == vi) {
      r.videoPts_s.push_back(static_cast<double>(pkt->pts) * av_q2d(vs->time_base));
      avcodec_send_packet(dec, pkt);
      drain();
    } else if (pkt->stream_index == ai) {
      if (r.firstAudioPts_s < 0)
        r.firstAudioPts_s = static_cast<double>(pkt->pts) * av_q2d(in->streams[ai]->time_base);
      r.audioBytes.insert(r.audioBytes.end(), pkt->data, pkt->data + pkt->size);
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(dec, nullptr);
  drain();
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  avformat_close_input(&in);
  return r;
}

std::vector<uint8_t> wavDataChunk(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  const std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (b.size() < 12 || std::memcmp(b.data(), "RIFF", 4) != 0 || std::memcmp(b.data() + 8, "WAVE", 4) != 0) {
    throw std::runtime_error(path.string() + " is not RIFF/WAVE");
  }
  size_t at = 12;
  while (at + 8 <= b.size()) {
    const uint32_t size =
        b[at + 4] | (b[at + 5] << 8) | (b[at + 6] << 16) | (static_cast<uint32_t>(b[at + 7]) << 24);
    if (std::memcmp(b.data() + at, "data", 4) == 0) {
      if (at + 8 + size > b.size()) throw std::runtime_error("data chunk runs past the end");
      return {b.begin() + static_cast<ptrdiff_t>(at + 8), b.begin() + static_cast<ptrdiff_t>(at + 8 + size)};
    }
    at += 8 + size + (size & 1);  // chunks are padded to even sizes
  }
  throw std::runtime_error(path.string() + " has no data chunk");
}

}  // namespace fala::test
