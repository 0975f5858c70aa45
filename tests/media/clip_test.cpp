// ClipWriter / ClipReader. The clips are checked twice: with the FFmpeg
// libraries directly (packet timestamps, raw PCM bytes, decoded pixels), and
// through fala's ClipReader.
#include "fala/media/clip.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/media/clip_reader.h"
#include "fala/media/encoded_video.h"

#include "media_test_util.h"
#include "support/test_support.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
}

namespace fala::media {
namespace {
namespace fs = std::filesystem;

using test_util::kH;
using test_util::kW;
using test_util::noiseAudio;
using test_util::syntheticFrame;
using test_util::writeClip;

/// The PCM bytes a lossless clip must carry for `a` (little-endian, interleaved).
std::string expectedPcmBytes(const AudioBuffer& a) {
  std::string out;
  auto put = [&out](uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  for (int32_t s : a.pcm) {
    const auto u = static_cast<uint32_t>(s);
    if (a.encoding == SampleEncoding::Pcm16) put(u >> 16, 2);
    if (a.encoding == SampleEncoding::Pcm24) put(u >> 8, 3);
    if (a.encoding == SampleEncoding::Pcm32) put(u, 4);
  }
  for (double x : a.fp) {
    if (a.encoding == SampleEncoding::Float32) {
      const float f = static_cast<float>(x);
      uint32_t u;
      std::memcpy(&u, &f, 4);
      put(u, 4);
    } else {
      uint64_t u;
      std::memcpy(&u, &x, 8);
      put(u, 8);
    }
  }
  return out;
}

const char* codecName(SampleEncoding e) {
  switch (e) {
    case SampleEncoding::Pcm16:
      return "pcm_s16le";
    case SampleEncoding::Pcm24:
      return "pcm_s24le";
    case SampleEncoding::Pcm32:
      return "pcm_s32le";
    case SampleEncoding::Float32:
      return "pcm_f32le";
    case SampleEncoding::Float64:
      return "pcm_f64le";
  }
  return "?";
}

size_t dirEntries(const fs::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

/// What the FFmpeg libraries see in a clip, read without fala's ClipReader.
struct RawClip {
  std::string videoCodec, audioCodec, pixelFormat;
  AVRational videoTimeBase{0, 1};
  std::vector<int64_t> videoPts;
  std::vector<std::vector<uint8_t>> rgba;  // decoded frames, converted from bgr0 here
  std::string pcm;                         // the audio packets' bytes, concatenated
  int sampleRate = 0, channels = 0;
};

RawClip readRaw(const fs::path& path) {
  RawClip raw;
  AVFormatContext* in = nullptr;
  if (avformat_open_input(&in, path.c_str(), nullptr, nullptr) < 0) throw std::runtime_error("open failed");
  avformat_find_stream_info(in, nullptr);
  const int vi = av_find_best_stream(in, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const int ai = av_find_best_stream(in, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  const AVStream* vs = in->streams[vi];
  raw.videoCodec = avcodec_get_name(vs->codecpar->codec_id);
  raw.pixelFormat = av_get_pix_fmt_name(static_cast<AVPixelFormat>(vs->codecpar->format));
  raw.videoTimeBase = vs->time_base;
  if (ai >= 0) {
    raw.audioCodec = avcodec_get_name(in->streams[ai]->codecpar->codec_id);
    raw.sampleRate = in->streams[ai]->codecpar->sample_rate;
    raw.channels = in->streams[ai]->codecpar->ch_layout.nb_channels;
  }
  const AVCodec* codec = avcodec_find_decoder(vs->codecpar->codec_id);
  AVCodecContext* dec = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(dec, vs->codecpar);
  avcodec_open2(dec, codec, nullptr);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(dec, frame) == 0) {
      EXPECT_EQ(frame->format, AV_PIX_FMT_BGR0);
      std::vector<uint8_t> img(static_cast<size_t>(frame->width) * frame->height * 4);
      for (int y = 0; y < frame->height; ++y) {
        for (int x = 0; x < frame->width; ++x) {
          const uint8_t* s = frame->data[0] + y * frame->linesize[0] + x * 4;
          uint8_t* d = &img[(static_cast<size_t>(y) * frame->width + x) * 4];
          d[0] = s[2], d[1] = s[1], d[2] = s[0], d[3] = 255;
        }
      }
      raw.rgba.push_back(std::move(img));
      av_frame_unref(frame);
    }
  };
  while (av_read_frame(in, pkt) >= 0) {
    if (pkt->stream_index == vi) {
      raw.videoPts.push_back(pkt->pts);
      avcodec_send_packet(dec, pkt);
      receive();
    } else if (pkt->stream_index == ai) {
      raw.pcm.append(reinterpret_cast<const char*>(pkt->data), static_cast<size_t>(pkt->size));
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(dec, nullptr);
  receive();
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  avformat_close_input(&in);
  return raw;
}

struct ClipCase {
  SampleEncoding encoding;
  FrameRate fps;
  int rate;
  int channels;
  std::string container;  // "mkv" or "mov"
};

class ClipRoundTrip : public ::testing::TestWithParam<ClipCase> {};

TEST_P(ClipRoundTrip, LosslessFramesExactTimesBitExactAudio) {
  const ClipCase c = GetParam();
  const fs::path dir = test::scratchDir("clip");
  const fs::path path = dir / ("clip." + c.container);
  const AudioBuffer audio = noiseAudio(2.0, c.rate, c.channels, c.encoding);
  const VideoFormat v{kW, kH, c.fps};
  writeClip(path, v, audio);
  EXPECT_EQ(dirEntries(dir), 1u) << "temporary files left beside the clip";

  const int64_t expectedFrames = static_cast<int64_t>(std::ceil(2.0 * c.fps.num / c.fps.den - 1e-9));
  const RawClip raw = readRaw(path);
  EXPECT_EQ(raw.videoCodec, "ffv1");
  EXPECT_EQ(raw.pixelFormat, "bgr0");
  EXPECT_EQ(raw.audioCodec, codecName(c.encoding));
  EXPECT_EQ(raw.sampleRate, c.rate);
  EXPECT_EQ(raw.channels, c.channels);
  ASSERT_EQ(static_cast<int64_t>(raw.videoPts.size()), expectedFrames);
  ASSERT_EQ(static_cast<int64_t>(raw.rgba.size()), expectedFrames);
  const AVRational tb = raw.videoTimeBase;
  for (int64_t k = 0; k < expectedFrames; ++k) {
    // pts·tb = k·den/num exactly in integers where the container has the
    // resolution (QuickTime: tb = 1/fps); Matroska: the nearest millisecond.
    const int64_t lhs = raw.videoPts[k] * tb.num * c.fps.num;
    const int64_t rhs = k * c.fps.den * tb.den;
    if (c.container == "mov") {
      ASSERT_EQ(lhs, rhs) << "frame " << k;
    } else {
      ASSERT_EQ(tb.num, 1);
      ASSERT_EQ(tb.den, 1000);
      const int64_t nearestMs = (2 * k * 1000 * c.fps.den + c.fps.num) / (2 * c.fps.num);
      ASSERT_EQ(raw.videoPts[k], nearestMs) << "frame " << k;
    }
    ASSERT_EQ(raw.rgba[k], syntheticFrame(k)) << "frame " << k << " is not pixel-identical";
  }
  EXPECT_EQ(raw.pcm, expectedPcmBytes(audio)) << "audio packets are not the input samples";

  ClipReader reader(path);
  const ClipInfo& info = reader.info();
  EXPECT_EQ(info.fps, c.fps);
  EXPECT_EQ(info.frameCount, expectedFrames);
  EXPECT_EQ(info.width, kW);
  EXPECT_EQ(info.height, kH);
  EXPECT_EQ(info.encoding, c.encoding);
  EXPECT_EQ(info.audioFrames, audio.frames());
  VideoFrame f;
  int64_t k = 0;
  while (reader.nextFrame(f)) {
    ASSERT_EQ(f.index, k);
    // Exactly k / fps: the reader snaps the container's rounded time back.
    ASSERT_EQ(f.pts_s, static_cast<double>(k) * c.fps.den / c.fps.num) << "frame " << k;
    ASSERT_EQ(f.rgba, syntheticFrame(k)) << "frame " << k;
    ++k;
  }
  EXPECT_EQ(k, expectedFrames);
  const AudioBuffer back = reader.readAudio();
  EXPECT_EQ(back.encoding, c.encoding);
  EXPECT_EQ(back.sampleRate, c.rate);
  EXPECT_EQ(back.channels, c.channels);
  EXPECT_EQ(back.pcm, audio.pcm);
  EXPECT_EQ(back.fp, audio.fp);
}

std::vector<ClipCase> clipCases() {
  std::vector<ClipCase> v;
  for (SampleEncoding e : {SampleEncoding::Pcm16, SampleEncoding::Pcm24, SampleEncoding::Pcm32,
                           SampleEncoding::Float32, SampleEncoding::Float64}) {
    v.push_back({e, {30, 1}, 48000, 2, "mkv"});
    v.push_back({e, {30000, 1001}, 44100, 1, "mkv"});
  }
  v.push_back({SampleEncoding::Pcm24, {30000, 1001}, 48000, 2, "mov"});
  v.push_back({SampleEncoding::Pcm16, {25, 1}, 16000, 1, "mov"});
  v.push_back({SampleEncoding::Pcm24, {30, 1}, 48000, 6, "mkv"});
  return v;
}

const char* encodingName(SampleEncoding e) {
  return codecName(e) + 4;
}

INSTANTIATE_TEST_SUITE_P(Encodings, ClipRoundTrip, ::testing::ValuesIn(clipCases()), [](const auto& p) {
  const ClipCase& c = p.param;
  return std::string(encodingName(c.encoding)) + "_" + std::to_string(c.fps.num) + "_" +
         std::to_string(c.fps.den) + "fps_" + std::to_string(c.rate) + "Hz_" + std::to_string(c.channels) +
         "ch_" + c.container;
});

TEST(Clip, FramesCoverTheAudioRoundedUp) {
  EXPECT_EQ(framesCovering(2.0, {30, 1}), 60);
  EXPECT_EQ(framesCovering(2.0, {30000, 1001}), 60);  // 59.94 frames
  EXPECT_EQ(framesCovering(2.0005, {30, 1}), 61);
  EXPECT_EQ(framesCovering(1001.0 / 30000.0 * 7, {30000, 1001}), 7);  // exactly k / fps → k
  EXPECT_EQ(framesCovering(0.0, {30, 1}), 0);
  EXPECT_EQ(framesCovering(noiseAudio(2.0, 48000, 1, SampleEncoding::Pcm16), {30, 1}), 60);
  AudioBuffer oneMore = noiseAudio(2.0, 48000, 1, SampleEncoding::Pcm16);
  oneMore.pcm.push_back(0);
  EXPECT_EQ(framesCovering(oneMore, {30, 1}), 61);

  // A clip of 2.01 s: 61 frames at 30 fps, the last one beyond the audio's end.
  const fs::path path = test::scratchDir("clip-cover") / "c.mkv";
  const AudioBuffer audio = noiseAudio(2.01, 16000, 1, SampleEncoding::Pcm16);
  writeClip(path, {kW, kH, {30, 1}}, audio);
  EXPECT_EQ(ClipReader(path).info().frameCount, 61);
}

// Issue 17, item 2: two clips of the same frames and samples differed in about
// 60 bytes (the muxer's date and random segment and track UIDs), so a rebuilt
// stimulus set never matched its manifest. Written more than a second apart
// (a date would differ), both ways of giving the video, both containers.
TEST(Clip, SameFramesAndSamplesGiveTheSameBytes) {
  const fs::path dir = test::scratchDir("clip-reproducible");
  const AudioBuffer audio = noiseAudio(0.5, 16000, 2, SampleEncoding::Pcm24);
  const VideoFormat format{kW, kH, {30, 1}};
  auto encoded = [&](const fs::path& path) {
    VideoEncoder encoder(format);
    for (int64_t k = 0; k < framesCovering(audio, format.fps); ++k) encoder.writeFrame(syntheticFrame(k));
    ClipWriter(path, encoder.finish(), audio).finish();
  };
  for (const std::string ext : {".mkv", ".mov"}) {
    writeClip(dir / ("a" + ext), format, audio);
    encoded(dir / ("encoded-a" + ext));
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    writeClip(dir / ("b" + ext), format, audio);
    encoded(dir / ("encoded-b" + ext));
    const std::string a = readFile(dir / ("a" + ext)), b = readFile(dir / ("b" + ext));
    ASSERT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << ext << ": two writes of the same clip differ";
    EXPECT_TRUE(readFile(dir / ("encoded-a" + ext)) == readFile(dir / ("encoded-b" + ext)))
        << ext << ": two writes of the same encoded video differ";
  }
  // The content still decides the bytes: one other sample gives another file.
  AudioBuffer other = audio;
  other.pcm[100] ^= 1 << 8;
  writeClip(dir / "other.mkv", format, other);
  EXPECT_FALSE(readFile(dir / "a.mkv") == readFile(dir / "other.mkv"));
}

TEST(Clip, FrameRateFromDouble) {
  EXPECT_EQ(FrameRate::fromDouble(29.97), (FrameRate{30000, 1001}));
  EXPECT_EQ(FrameRate::fromDouble(30000.0 / 1001.0), (FrameRate{30000, 1001}));
  EXPECT_EQ(FrameRate::fromDouble(59.94), (FrameRate{60000, 1001}));
  EXPECT_EQ(FrameRate::fromDouble(30.0), (FrameRate{30, 1}));
  EXPECT_EQ(FrameRate::fromDouble(12.5), (FrameRate{25, 2}));
  EXPECT_THROW(FrameRate::fromDouble(0.0), std::invalid_argument);
  EXPECT_THROW(FrameRate::fromDouble(std::nan("")), std::invalid_argument);
}

TEST(Clip, WriterDestroyedBeforeFinishLeavesNothing) {
  const fs::path dir = test::scratchDir("clip-abort");
  {
    ClipWriter writer(dir / "c.mkv", {kW, kH, {30, 1}}, noiseAudio(1.0, 16000, 1, SampleEncoding::Pcm16));
    for (int k = 0; k < 10; ++k) writer.writeFrame(syntheticFrame(k));
    EXPECT_EQ(dirEntries(dir), 1u);  // the temporary, under another name
    EXPECT_FALSE(fs::exists(dir / "c.mkv"));
  }
  EXPECT_EQ(dirEntries(dir), 0u);
}

TEST(Clip, WriterRefusesWrongFrameCountsAndSizes) {
  const fs::path dir = test::scratchDir("clip-count");
  {
    ClipWriter writer(dir / "c.mkv", {kW, kH, {10, 1}}, noiseAudio(0.2, 16000, 1, SampleEncoding::Pcm16));
    EXPECT_EQ(writer.framesExpected(), 2);
    EXPECT_THROW(writer.writeFrame(std::vector<uint8_t>(10)), std::invalid_argument);
    writer.writeFrame(syntheticFrame(0));
    EXPECT_THROW(writer.finish(), std::logic_error);  // one frame short of the audio
    writer.writeFrame(syntheticFrame(1));
    EXPECT_THROW(writer.writeFrame(syntheticFrame(2)), std::logic_error);  // beyond the audio
    writer.finish();
  }
  EXPECT_EQ(dirEntries(dir), 1u);
  EXPECT_EQ(ClipReader(dir / "c.mkv").info().frameCount, 2);
}

TEST(Clip, BottomFirstRowsAreFlipped) {
  const fs::path path = test::scratchDir("clip-flip") / "c.mkv";
  std::vector<uint8_t> img = syntheticFrame(5), flipped(img.size());
  for (int y = 0; y < kH; ++y) {
    std::memcpy(&flipped[static_cast<size_t>(kH - 1 - y) * kW * 4], &img[static_cast<size_t>(y) * kW * 4],
                kW * 4);
  }
  {
    ClipWriter writer(path, {kW, kH, {30, 1}}, AudioBuffer{});
    writer.writeFrame(flipped, RowOrder::BottomFirst);
    writer.finish();
  }
  ClipReader reader(path);
  EXPECT_FALSE(reader.info().hasAudio);
  VideoFrame f;
  ASSERT_TRUE(reader.nextFrame(f));
  EXPECT_EQ(f.rgba, img);
  EXPECT_FALSE(reader.nextFrame(f));
  EXPECT_THROW(reader.readAudio(), InputError);
}

TEST(Clip, ReaderErrorsNameTheFile) {
  const fs::path dir = test::scratchDir("clip-bad");
  const fs::path text = dir / "text.mkv";
  test::writeText(text, "not a clip at all\n");
  for (const fs::path& p : {dir / "missing.mkv", text, test::fixture("audio/flac16_mono_8k.flac")}) {
    try {
      ClipReader r(p);
      FAIL() << p << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, p.string()) << e.what();
    }
  }
}

TEST(Clip, TruncatedClipNeverCrashes) {
  const fs::path dir = test::scratchDir("clip-trunc");
  const fs::path good = dir / "good.mkv", cut = dir / "cut.mkv";
  writeClip(good, {kW, kH, {30, 1}}, noiseAudio(1.0, 16000, 1, SampleEncoding::Pcm16));
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t keep : {bytes.size() / 2, size_t{300}, size_t{40}}) {
    test::writeText(cut, bytes.substr(0, keep));
    try {
      ClipReader r(cut);
      VideoFrame f;
      int64_t n = 0;
      while (r.nextFrame(f)) ++n;
      EXPECT_LT(n, 30) << "kept " << keep << " bytes";  // fewer frames than the whole clip's 30
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, cut.string());
    }
  }
}

}  // namespace
}  // namespace fala::media
