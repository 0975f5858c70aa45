// `fala render` end to end, checked by decoding the clip with libavformat
// directly: frame count, frame times, lossless video, bit-identical audio for
// 16-bit, 24-bit and float inputs, mono and stereo, 22.05/44.1/48 kHz.
#include <cmath>

#include <gtest/gtest.h>

#include "fala/media/clip.h"
#include "fala/media/clip_reader.h"
#include "fala/render/image.h"

#include "compose_test_util.h"
#include "ffmpeg_probe.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;
using media::SampleEncoding;

struct ClipCase {
  const char* name;
  SampleEncoding encoding;
  int rate;
  int channels;
  const char* fps;  ///< as given on the command line
  media::FrameRate rational;
  double duration_s;  ///< audio length: the 1.6-s transcription plus a little
};

class RenderedClip : public ::testing::TestWithParam<ClipCase> {};

TEST_P(RenderedClip, FramesCoverTheAudioAtExactTimesAndTheAudioIsBitIdentical) {
  const ClipCase& c = GetParam();
  const fs::path dir = scratchDir(std::string("clip-") + c.name);
  const fs::path wav = dir / "in.wav", clip = dir / "out.mkv";
  const media::AudioBuffer audio = testAudio(c.encoding, c.rate, c.channels, c.duration_s);
  media::writeWav(wav, audio);

  const RunResult r = runFala({"render", "--audio", wav.string(), "--phones", demoTextGrid().string(),
                               "--fps", c.fps, "--size", "96x72", "-o", clip.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;

  const ProbedClip p = probeClip(clip);
  EXPECT_EQ(p.videoCodec, "ffv1");
  EXPECT_EQ(p.width, 96);
  EXPECT_EQ(p.height, 72);
  // Frame count: ceil(audio duration × fps), computed here from the sample count.
  const double frames_exact =
      static_cast<double>(audio.frames()) * c.rational.num / (c.rate * c.rational.den);
  const auto expected = static_cast<int64_t>(std::ceil(frames_exact - 1e-9));
  EXPECT_EQ(static_cast<int64_t>(p.videoPts_s.size()), expected);
  EXPECT_EQ(p.decodedFrames, expected);
  // Matroska stores whole milliseconds: frame k within 0.5 ms of k / fps.
  for (size_t k = 0; k < p.videoPts_s.size(); ++k) {
    ASSERT_NEAR(p.videoPts_s[k], c.rational.frameTime_s(static_cast<int64_t>(k)), 0.5e-3 + 1e-12)
        << "frame " << k;
  }
  // The audio packets hold exactly the WAV's data chunk, byte for byte.
  EXPECT_EQ(p.sampleRate, c.rate);
  EXPECT_EQ(p.channels, c.channels);
  EXPECT_EQ(p.firstAudioPts_s, 0.0);
  const std::vector<uint8_t> pcm = wavDataChunk(wav);
  ASSERT_EQ(p.audioBytes.size(), pcm.size()) << p.audioCodec;
  EXPECT_TRUE(p.audioBytes == pcm) << "audio bytes differ from the input WAV";

  // Through fala's reader: frame k is at exactly k / fps after snapping.
  media::ClipReader reader(clip);
  EXPECT_EQ(reader.info().fps, c.rational);
  media::VideoFrame f;
  int64_t k = 0;
  while (reader.nextFrame(f)) {
    ASSERT_EQ(f.index, k);
    ASSERT_EQ(f.pts_s, c.rational.frameTime_s(k)) << "frame " << k;
    ++k;
  }
  EXPECT_EQ(k, expected);
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, RenderedClip,
    ::testing::Values(
        ClipCase{"s16_mono_22k", SampleEncoding::Pcm16, 22050, 1, "30", {30, 1}, 1.6},
        ClipCase{"s24_stereo_44k", SampleEncoding::Pcm24, 44100, 2, "30", {30, 1}, 1.6123},
        ClipCase{"f32_stereo_48k", SampleEncoding::Float32, 48000, 2, "29.97", {30000, 1001}, 1.6071},
        ClipCase{"s16_stereo_48k", SampleEncoding::Pcm16, 48000, 2, "25", {25, 1}, 1.65},
        ClipCase{"f32_mono_22k", SampleEncoding::Float32, 22050, 1, "30", {30, 1}, 1.6301},
        ClipCase{"s24_mono_48k", SampleEncoding::Pcm24, 48000, 1, "30000/1001", {30000, 1001}, 1.601}),
    [](const auto& param) { return std::string(param.param.name); });

TEST(RenderedClip, FramesFolderHoldsTheClipsFramesExactly) {
  const fs::path dir = scratchDir("clip-frames");
  const fs::path wav = dir / "in.wav", clip = dir / "out.mkv", frames = dir / "frames";
  media::writeWav(wav, testAudio(SampleEncoding::Pcm16, 22050, 1, 1.6));
  const RunResult r = runFala({"render", "--audio", wav.string(), "--phones", demoTextGrid().string(),
                               "--size", "128x96", "-o", clip.string(), "--frames", frames.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ProbedClip p = probeClip(clip, true);
  ASSERT_EQ(p.rgba.size(), 48u);  // 1.6 s × 30 fps
  for (size_t k = 0; k < p.rgba.size(); k += 7) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", k);
    const render::Image png = render::readImage(frames / name);
    ASSERT_EQ(png.width, 128);
    ASSERT_EQ(png.height, 96);
    EXPECT_TRUE(png.rgba == p.rgba[k]) << "frame " << k << " of the clip differs from " << name;
  }
  EXPECT_TRUE(fs::exists(frames / "frame_000047.png"));
  EXPECT_FALSE(fs::exists(frames / "frame_000048.png"));
}

}  // namespace
}  // namespace fala::test
