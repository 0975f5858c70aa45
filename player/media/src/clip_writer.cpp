// ClipWriter: FFV1 (bgr0) + PCM in Matroska or QuickTime, written atomically.
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fala/core/files.h"
#include "fala/media/clip.h"

#include "ffmpeg_util.h"

extern "C" {
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
}

namespace fala::media {
namespace fs = std::filesystem;

namespace {

static_assert(AV_PIX_FMT_0RGB32 == AV_PIX_FMT_BGR0, "the RGBA shuffles assume a little-endian machine");

constexpr int kAudioChunkFrames = 1024;  // PCM samples per channel per packet

struct PcmCodec {
  AVCodecID id;
  AVSampleFormat format;
  int rawBits;
};

PcmCodec pcmCodecFor(SampleEncoding e) {
  switch (e) {
    case SampleEncoding::Pcm16:
      return {AV_CODEC_ID_PCM_S16LE, AV_SAMPLE_FMT_S16, 16};
    // pcm_s24le takes left-justified 32-bit input and stores its upper 24 bits.
    case SampleEncoding::Pcm24:
      return {AV_CODEC_ID_PCM_S24LE, AV_SAMPLE_FMT_S32, 24};
    case SampleEncoding::Pcm32:
      return {AV_CODEC_ID_PCM_S32LE, AV_SAMPLE_FMT_S32, 32};
    case SampleEncoding::Float32:
      return {AV_CODEC_ID_PCM_F32LE, AV_SAMPLE_FMT_FLT, 32};
    case SampleEncoding::Float64:
      return {AV_CODEC_ID_PCM_F64LE, AV_SAMPLE_FMT_DBL, 64};
  }
  throw std::invalid_argument("unknown sample encoding");
}

const char* muxerFor(const fs::path& target) {
  std::string ext = target.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".mov") return "mov";
  return "matroska";
}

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

struct ClipWriter::Impl {
  AtomicOutput out;  // declared first: destroyed last, after the file is closed
  VideoFormat video;
  AudioBuffer audio;
  AVFormatContext* mux = nullptr;
  ff::CodecContextPtr venc, aenc;
  AVStream* vstream = nullptr;
  AVStream* astream = nullptr;
  ff::FramePtr vframe, aframe;
  ff::PacketPtr packet = ff::allocPacket();
  int64_t framesWritten = 0;
  int64_t framesExpected = 0;
  int64_t audioFramesSent = 0;  // sample frames handed to the PCM encoder
  bool finished = false;

  Impl(const fs::path& target, const VideoFormat& v, AudioBuffer a)
      : out(target), video(v), audio(std::move(a)) {}

  ~Impl() {
    if (mux) {
      if (mux->pb) avio_closep(&mux->pb);
      avformat_free_context(mux);
    }
  }

  void openMuxer(const fs::path& target) {
    ff::check(avformat_alloc_output_context2(&mux, nullptr, muxerFor(target), out.tempPath().c_str()),
              "cannot create a clip container for " + target.string());
  }

  void openVideo() {
    const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_FFV1);
    if (!codec) throw SystemError("this FFmpeg has no FFV1 encoder");
    venc.reset(avcodec_alloc_context3(codec));
    AVCodecContext* c = venc.get();
    c->width = video.width;
    c->height = video.height;
    c->pix_fmt = AV_PIX_FMT_0RGB32;  // lossless RGB; FFV1 codes it with a reversible colour transform
    c->time_base = AVRational{video.fps.den, video.fps.num};  // 1/fps: frame k has pts k
    c->framerate = AVRational{video.fps.num, video.fps.den};
    c->gop_size = 1;
    c->level = 3;  // FFV1 version 3: slices, hence slice threads
    c->slices = video.slices;
    c->thread_count = video.threads;
    c->thread_type = FF_THREAD_SLICE;
    if (mux->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    ff::check(avcodec_open2(c, codec, nullptr), "cannot open the FFV1 encoder");
    vstream = avformat_new_stream(mux, nullptr);
    if (!vstream) throw SystemError("FFmpeg: cannot add a video stream");
    ff::check(avcodec_parameters_from_context(vstream->codecpar, c), "FFV1 parameters");
    vstream->time_base = c->time_base;
    vstream->avg_frame_rate = c->framerate;
    vstream->r_frame_rate = c->framerate;
    // The exact rational survives Matroska, whose frame duration is whole nanoseconds.
    const std::string fps = std::to_string(video.fps.num) + "/" + std::to_string(video.fps.den);
    av_dict_set(&vstream->metadata, "FALA_FPS", fps.c_str(), 0);
    vframe = ff::allocFrame();
    vframe->format = c->pix_fmt;
    vframe->width = c->width;
    vframe->height = c->height;
    ff::check(av_frame_get_buffer(vframe.get(), 0), "video frame buffer");
  }

  void openAudio() {
    const PcmCodec pcm = pcmCodecFor(audio.encoding);
    const AVCodec* codec = avcodec_find_encoder(pcm.id);
    if (!codec) throw SystemError(std::string("this FFmpeg has no ") + avcodec_get_name(pcm.id) + " encoder");
    aenc.reset(avcodec_alloc_context3(codec));
    AVCodecContext* c = aenc.get();
    c->sample_fmt = pcm.format;
    c->sample_rate = audio.sampleRate;
    c->bits_per_raw_sample = pcm.rawBits;
    av_channel_layout_default(&c->ch_layout, audio.channels);
    c->time_base = AVRational{1, audio.sampleRate};
    if (mux->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    ff::check(avcodec_open2(c, codec, nullptr), "cannot open the PCM encoder");
    astream = avformat_new_stream(mux, nullptr);
    if (!astream) throw SystemError("FFmpeg: cannot add an audio stream");
    ff::check(avcodec_parameters_from_context(astream->codecpar, c), "PCM parameters");
    astream->time_base = c->time_base;
    aframe = ff::allocFrame();
  }

  /// Moves every packet the encoder has ready into the container.
  void drain(AVCodecContext* enc, AVStream* stream) {
    for (;;) {
      const int r = avcodec_receive_packet(enc, packet.get());
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      ff::check(r, "encoding failed");
      av_packet_rescale_ts(packet.get(), enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      ff::check(av_interleaved_write_frame(mux, packet.get()), "cannot write to " + out.tempPath().string());
    }
  }

  /// Encodes sample frames [audioFramesSent, upTo) in chunks.
  void sendAudioUpTo(int64_t upTo) {
    if (!aenc) return;
    upTo = std::min(upTo, audio.frames());
    const PcmCodec pcm = pcmCodecFor(audio.encoding);
    while (audioFramesSent < upTo) {
      const int n = static_cast<int>(std::min<int64_t>(kAudioChunkFrames, upTo - audioFramesSent));
      av_frame_unref(aframe.get());
      aframe->format = pcm.format;
      aframe->nb_samples = n;
      aframe->sample_rate = audio.sampleRate;
      ff::check(av_channel_layout_copy(&aframe->ch_layout, &aenc->ch_layout), "channel layout");
      ff::check(av_frame_get_buffer(aframe.get(), 0), "audio frame buffer");
      fillAudio(aframe->data[0], audioFramesSent, n);
      aframe->pts = audioFramesSent;  // time base 1/sampleRate
      ff::check(avcodec_send_frame(aenc.get(), aframe.get()), "PCM encoding");
      drain(aenc.get(), astream);
      audioFramesSent += n;
    }
  }

  /// Copies n interleaved sample frames from `first` into the encoder's sample format.
  void fillAudio(uint8_t* dst, int64_t first, int n) {
    const size_t begin = static_cast<size_t>(first) * audio.channels;
    const size_t count = static_cast<size_t>(n) * audio.channels;
    switch (audio.encoding) {
      case SampleEncoding::Pcm16: {
        auto* d = reinterpret_cast<int16_t*>(dst);
        for (size_t i = 0; i < count; ++i) d[i] = static_cast<int16_t>(audio.pcm[begin + i] >> 16);
        break;
      }
      case SampleEncoding::Pcm24:
      case SampleEncoding::Pcm32:
        std::memcpy(dst, audio.pcm.data() + begin, count * sizeof(int32_t));
        break;
      case SampleEncoding::Float32: {
        auto* d = reinterpret_cast<float*>(dst);
        for (size_t i = 0; i < count; ++i) d[i] = static_cast<float>(audio.fp[begin + i]);
        break;
      }
      case SampleEncoding::Float64:
        std::memcpy(dst, audio.fp.data() + begin, count * sizeof(double));
        break;
    }
  }

  /// Audio sample frames up to the start of video frame k: ceil(k / fps × rate).
  int64_t audioFramesBefore(int64_t k) const {
    const int64_t numer = k * video.fps.den * static_cast<int64_t>(audio.sampleRate);
    return (numer + video.fps.num - 1) / video.fps.num;
  }
};

ClipWriter::ClipWriter(const fs::path& target, const VideoFormat& video, AudioBuffer audio) {
  if (video.width < 1 || video.height < 1) throw std::invalid_argument("clip width and height must be ≥ 1");
  if (video.fps.num < 1 || video.fps.den < 1) throw std::invalid_argument("clip frame rate must be positive");
  if (audio.frames() > 0 && (audio.sampleRate <= 0 || audio.channels <= 0)) {
    throw std::invalid_argument("clip audio needs a sample rate and channels");
  }
  impl_ = std::make_unique<Impl>(target, video, std::move(audio));
  Impl& m = *impl_;
  m.openMuxer(target);
  m.openVideo();
  if (m.audio.frames() > 0) m.openAudio();
  m.framesExpected = framesCovering(m.audio, video.fps);
  ff::check(avio_open(&m.mux->pb, m.out.tempPath().c_str(), AVIO_FLAG_WRITE),
            "cannot create " + m.out.tempPath().string());
  ff::check(avformat_write_header(m.mux, nullptr), "cannot write the header of " + target.string());
}

ClipWriter::~ClipWriter() = default;

void ClipWriter::writeFrame(std::span<const uint8_t> rgba, RowOrder order) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("ClipWriter: writeFrame after finish");
  const int w = m.video.width, h = m.video.height;
  if (rgba.size() != static_cast<size_t>(w) * h * 4) {
    throw std::invalid_argument("ClipWriter: frame is " + std::to_string(rgba.size()) + " bytes, expected " +
                                std::to_string(static_cast<size_t>(w) * h * 4) + " (RGBA8, " +
                                std::to_string(w) + "x" + std::to_string(h) + ")");
  }
  if (m.framesExpected > 0 && m.framesWritten >= m.framesExpected) {
    throw std::logic_error("ClipWriter: the audio is covered by " + std::to_string(m.framesExpected) +
                           " frames; no more may be written");
  }
  ff::check(av_frame_make_writable(m.vframe.get()), "video frame buffer");
  for (int y = 0; y < h; ++y) {
    const int srcRow = order == RowOrder::TopFirst ? y : h - 1 - y;
    rgbaToBgr0(rgba.data() + static_cast<size_t>(srcRow) * w * 4,
               m.vframe->data[0] + y * m.vframe->linesize[0], w);
  }
  m.vframe->pts = m.framesWritten;  // time base 1/fps
  ff::check(avcodec_send_frame(m.venc.get(), m.vframe.get()), "FFV1 encoding");
  m.drain(m.venc.get(), m.vstream);
  ++m.framesWritten;
  m.sendAudioUpTo(m.audioFramesBefore(m.framesWritten));  // keeps the streams interleaved
}

void ClipWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  if (m.framesWritten == 0) throw std::logic_error("ClipWriter: a clip needs at least one frame");
  if (m.framesExpected > 0 && m.framesWritten != m.framesExpected) {
    throw std::logic_error("ClipWriter: " + std::to_string(m.framesWritten) +
                           " frames written, the audio needs " + std::to_string(m.framesExpected));
  }
  m.sendAudioUpTo(m.audio.frames());
  ff::check(avcodec_send_frame(m.venc.get(), nullptr), "FFV1 flush");
  m.drain(m.venc.get(), m.vstream);
  if (m.aenc) {
    ff::check(avcodec_send_frame(m.aenc.get(), nullptr), "PCM flush");
    m.drain(m.aenc.get(), m.astream);
  }
  ff::check(av_write_trailer(m.mux), "cannot finish " + m.out.tempPath().string());
  ff::check(avio_closep(&m.mux->pb), "cannot close " + m.out.tempPath().string());
  m.out.commit();
  m.finished = true;
}

int64_t ClipWriter::framesWritten() const {
  return impl_->framesWritten;
}
int64_t ClipWriter::framesExpected() const {
  return impl_->framesExpected;
}

}  // namespace fala::media
