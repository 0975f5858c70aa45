// `fala render` refuses bad input with exit code 2 and a message naming the
// file, and leaves no clip (nor a temporary of one) behind.
#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "compose_test_util.h"
#include "support/float_wav.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Outcome {
  RunResult run;
  fs::path out;
  std::vector<std::string> before, after;
};

/// Runs `fala render` in `dir` (which holds the inputs) writing dir/out.mkv.
Outcome render(const fs::path& dir, const fs::path& wav, std::vector<std::string> extra = {}) {
  Outcome o;
  o.out = dir / "out.mkv";
  o.before = folderEntries(dir);
  std::vector<std::string> args{"render", "--audio", wav.string(), "--phones",    demoTextGrid().string(),
                                "--size", "64x48",   "-o",         o.out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  o.run = runFala(args);
  o.after = folderEntries(dir);
  return o;
}

void expectRefused(const Outcome& o, const std::string& fileNamed, const std::string& what) {
  EXPECT_EQ(o.run.exitCode, 2) << o.run.err;
  EXPECT_THAT(o.run.err, HasSubstr(fileNamed));
  EXPECT_THAT(o.run.err, HasSubstr(what));
  EXPECT_FALSE(fs::exists(o.out));
  EXPECT_EQ(o.after, o.before) << "something was left in the output folder";
}

fs::path goodWav(const fs::path& dir, double duration_s = 1.6) {
  const fs::path wav = dir / "speech.wav";
  media::writeWav(wav, testAudio(media::SampleEncoding::Pcm16, 22050, 1, duration_s));
  return wav;
}

TEST(BadInput, BrokenGltfIsRefusedNamingTheFile) {
  const fs::path dir = scratchDir("bad-gltf");
  const fs::path glb = dir / "broken-head.glb";
  // A GLB header announcing more bytes than there are, then a cut JSON chunk.
  writeText(glb, std::string("glTF\x02\0\0\0\xff\x00\x00\x00", 12) + "\x40\0\0\0JSON{\"asset\":{\"vers");
  const Outcome o = render(dir, goodWav(dir), {"--head", glb.string()});
  expectRefused(o, "broken-head.glb", "");
}

TEST(BadInput, HeadWithoutLandmarksIsRefusedNamingThem) {
  const fs::path dir = scratchDir("bad-landmarks");
  // A valid one-triangle glTF with its buffer inline and no landmarks anywhere.
  const fs::path gltf = dir / "bare-head.gltf";
  writeText(gltf, R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
    "meshes":[{"name":"skin","primitives":[{"attributes":{"POSITION":0}}]}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
    "bufferViews":[{"buffer":0,"byteLength":36}],
    "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})");
  const Outcome o = render(dir, goodWav(dir), {"--head", gltf.string()});
  expectRefused(o, "bare-head.gltf", "p1");
  EXPECT_THAT(o.run.err, HasSubstr("tmj_centre"));  // one message naming all missing landmarks
}

TEST(BadInput, AudioShorterThanTheTranscriptionIsRefused) {
  const fs::path dir = scratchDir("bad-short");
  const Outcome o = render(dir, goodWav(dir, 1.2));
  expectRefused(o, "speech.wav", "shorter than its transcription");
  EXPECT_THAT(o.run.err, HasSubstr("eu-falo-papa.TextGrid"));
}

TEST(BadInput, AudioMuchLongerThanTheTranscriptionIsRefused) {
  const fs::path dir = scratchDir("bad-long");
  const Outcome o = render(dir, goodWav(dir, 6.0));
  expectRefused(o, "speech.wav", "longer than its transcription");
}

TEST(BadInput, UnreadableWavIsRefusedNamingTheFile) {
  const fs::path dir = scratchDir("bad-wav");
  const fs::path wav = dir / "garbled.wav";
  writeText(wav, std::string("RIFF\x24\x00\x00\x00WAVEfmt ", 16) + std::string(40, '\x7f'));
  const Outcome o = render(dir, wav);
  expectRefused(o, "garbled.wav", "");
}

TEST(BadInput, ASmallOverrunOfTheTranscriptionIsAccepted) {
  // The tolerance for the rounding of segmentation tools: 10 ms.
  const fs::path dir = scratchDir("ok-short");
  const Outcome o = render(dir, goodWav(dir, 1.595));
  EXPECT_EQ(o.run.exitCode, 0) << o.run.err;
  EXPECT_TRUE(fs::exists(o.out));
}

// Issue 17, item 3: NaN and Inf samples were copied into the clip (exit 0).
TEST(BadInput, NonFiniteSamplesAreRefusedNamingTheFileAndTime) {
  const fs::path dir = scratchDir("bad-nonfinite");
  const float values[] = {std::nanf(""), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()};
  for (float value : values) {
    std::vector<float> samples(static_cast<size_t>(1.6 * 22050), 0.1f);
    samples[22050] = value;  // 1 s
    const fs::path wav = dir / "float-speech.wav";
    writeFloatWav(wav, samples, 22050);
    const Outcome o = render(dir, wav);
    expectRefused(o, "float-speech.wav", "non-finite sample");
    EXPECT_THAT(o.run.err, HasSubstr("at 1.000000 s"));
    fs::remove(wav);
  }
}

// Issue 17, item 7: a --landmarks file with the default head was silently ignored.
TEST(BadInput, LandmarksFileWithTheDefaultHeadIsRefused) {
  const fs::path dir = scratchDir("bad-default-landmarks");
  writeText(dir / "marks.json", "{ not json");
  const Outcome o = render(dir, goodWav(dir), {"--landmarks", (dir / "marks.json").string()});
  expectRefused(o, "marks.json", "the default head has its own landmarks");
  EXPECT_THAT(o.run.err, HasSubstr("--landmarks"));
}

// Issue 17, item 7: a missing head was reported only after the other work.
// The head is read first: with a missing head and a bad audio file, the
// message is about the head.
TEST(BadInput, MissingHeadIsReportedBeforeAnyOtherWork) {
  const fs::path dir = scratchDir("bad-missing-head");
  std::vector<float> samples(static_cast<size_t>(1.6 * 22050), 0.1f);
  samples[100] = std::nanf("");
  writeFloatWav(dir / "float-speech.wav", samples, 22050);
  const Outcome o = render(dir, dir / "float-speech.wav", {"--head", (dir / "absent-head.glb").string()});
  expectRefused(o, "absent-head.glb", "");
  EXPECT_THAT(o.run.err, ::testing::Not(HasSubstr("non-finite"))) << "the audio was read before the head";
}

}  // namespace
}  // namespace fala::test
