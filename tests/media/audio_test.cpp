// readAudio / fromDouble / writeWav: bit-exact round trips for every encoding,
// and the documented behaviour on odd inputs (tests/fixtures/audio/README.md).
#include "fala/media/audio.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"

#include "support/float_wav.h"
#include "support/test_support.h"

namespace fala::media {
namespace {
namespace fs = std::filesystem;

const char* name(SampleEncoding e) {
  switch (e) {
    case SampleEncoding::Pcm16:
      return "Pcm16";
    case SampleEncoding::Pcm24:
      return "Pcm24";
    case SampleEncoding::Pcm32:
      return "Pcm32";
    case SampleEncoding::Float32:
      return "Float32";
    case SampleEncoding::Float64:
      return "Float64";
  }
  return "?";
}

/// Uniform noise in [-1, 1] with the extremes included, so full-scale codes occur.
std::vector<double> noise(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  if (n >= 2) {
    v[0] = 1.0;
    v[1] = -1.0;
  }
  return v;
}

size_t dirEntries(const fs::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

struct RoundTripCase {
  SampleEncoding encoding;
  int channels;
  int rate;
};

class AudioRoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(AudioRoundTrip, WavRoundTripIsBitExact) {
  const RoundTripCase c = GetParam();
  const fs::path dir = test::scratchDir("audio-rt");
  const size_t frames = static_cast<size_t>(c.rate / 10);  // 100 ms
  const AudioBuffer original =
      fromDouble(noise(frames * c.channels, 7u + c.channels), c.rate, c.channels, c.encoding);
  ASSERT_EQ(original.frames(), static_cast<int64_t>(frames));
  const fs::path wav = dir / "rt.wav";
  writeWav(wav, original);
  EXPECT_EQ(dirEntries(dir), 1u) << "a temporary file was left beside the output";

  const AudioBuffer back = readAudio(wav);
  EXPECT_EQ(back.encoding, c.encoding) << name(c.encoding);
  EXPECT_EQ(back.sampleRate, c.rate);
  EXPECT_EQ(back.channels, c.channels);
  EXPECT_EQ(back.pcm, original.pcm);  // exact equality of every sample
  EXPECT_EQ(back.fp, original.fp);
}

std::vector<RoundTripCase> allCases() {
  std::vector<RoundTripCase> v;
  for (SampleEncoding e : {SampleEncoding::Pcm16, SampleEncoding::Pcm24, SampleEncoding::Pcm32,
                           SampleEncoding::Float32, SampleEncoding::Float64}) {
    for (int ch : {1, 2}) {
      for (int rate : {16000, 44100, 48000}) v.push_back({e, ch, rate});
    }
  }
  v.push_back({SampleEncoding::Pcm24, 6, 48000});  // > 2 channels: WAVE_FORMAT_EXTENSIBLE
  return v;
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, AudioRoundTrip, ::testing::ValuesIn(allCases()), [](const auto& p) {
  return std::string(name(p.param.encoding)) + "_" + std::to_string(p.param.channels) + "ch_" +
         std::to_string(p.param.rate);
});

TEST(Audio, TwentyFourBitCodesSurviveExactly) {
  // Extreme and small 24-bit codes, left-justified (code << 8).
  const std::vector<int32_t> codes = {0, 1, -1, 0x7FFFFF, -0x800000, 0x123456, -0x654321, 2, -2};
  AudioBuffer a;
  a.sampleRate = 48000;
  a.channels = 1;
  a.encoding = SampleEncoding::Pcm24;
  for (int32_t c : codes) a.pcm.push_back(static_cast<int32_t>(static_cast<uint32_t>(c) << 8));
  const fs::path wav = test::scratchDir("audio-24") / "codes.wav";
  writeWav(wav, a);
  const AudioBuffer b = readAudio(wav);
  ASSERT_EQ(b.encoding, SampleEncoding::Pcm24);
  ASSERT_EQ(b.pcm.size(), codes.size());
  for (size_t i = 0; i < codes.size(); ++i) EXPECT_EQ(b.pcm[i] >> 8, codes[i]) << "code " << i;
  EXPECT_DOUBLE_EQ(b.sample(3, 0), 8388607.0 / 8388608.0);
  EXPECT_DOUBLE_EQ(b.sample(4, 0), -1.0);
}

TEST(Audio, FromDoubleRoundsToNearestCode) {
  const double lsb = 1.0 / 32768.0;
  const AudioBuffer a = fromDouble({0.4 * lsb, 0.6 * lsb, -0.6 * lsb, 100.49 * lsb, 1.0, -1.0}, 16000, 1,
                                   SampleEncoding::Pcm16);
  const std::vector<int32_t> expected16 = {0, 1, -1, 100, 32767, -32768};
  ASSERT_EQ(a.pcm.size(), expected16.size());
  for (size_t i = 0; i < expected16.size(); ++i) EXPECT_EQ(a.pcm[i], expected16[i] * 65536) << i;
  // Round trip through toDouble is within half an LSB everywhere but +1.0 (one LSB below).
  const std::vector<double> d = fromDouble({0.3, -0.7}, 16000, 1, SampleEncoding::Pcm24).toDouble();
  EXPECT_NEAR(d[0], 0.3, 0.5 / 8388608.0);
  EXPECT_NEAR(d[1], -0.7, 0.5 / 8388608.0);
}

TEST(Audio, FromDoubleRefusesValuesBeyondFullScale) {
  for (SampleEncoding e : {SampleEncoding::Pcm16, SampleEncoding::Pcm24, SampleEncoding::Pcm32,
                           SampleEncoding::Float32, SampleEncoding::Float64}) {
    EXPECT_THROW(fromDouble({0.0, 1.0000001, 0.0, 0.0}, 16000, 2, e), InputError) << name(e);
    EXPECT_THROW(fromDouble({-1.5}, 16000, 1, e), InputError) << name(e);
    EXPECT_THROW(fromDouble({std::nan("")}, 16000, 1, e), InputError) << name(e);
  }
  try {
    fromDouble({0.0, 0.0, 0.0, 2.0}, 16000, 2, SampleEncoding::Pcm16);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1, channel 1"), std::string::npos) << e.what();
  }
}

TEST(Audio, FromDoubleFloat32StoresFloatValues) {
  const AudioBuffer a = fromDouble({0.1}, 16000, 1, SampleEncoding::Float32);
  EXPECT_EQ(a.fp[0], static_cast<double>(0.1f));
  EXPECT_TRUE(a.pcm.empty());
}

TEST(Audio, MonoAveragesChannels) {
  const AudioBuffer a = fromDouble({0.5, -0.25, 1.0, 0.0}, 44100, 2, SampleEncoding::Float64);
  EXPECT_EQ(a.frames(), 2);
  EXPECT_DOUBLE_EQ(a.duration_s(), 2.0 / 44100.0);
  const std::vector<double> m = a.mono();
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0], 0.125);
  EXPECT_DOUBLE_EQ(m[1], 0.5);
}

TEST(Audio, WriteWavRefusesBitsTheEncodingCannotHold) {
  AudioBuffer a;
  a.sampleRate = 16000;
  a.channels = 1;
  a.encoding = SampleEncoding::Pcm16;
  a.pcm = {0x00010000, 0x00000001};  // second sample has bits below the 16-bit code
  const fs::path dir = test::scratchDir("audio-bits");
  EXPECT_THROW(writeWav(dir / "x.wav", a), std::invalid_argument);
  EXPECT_EQ(dirEntries(dir), 0u) << "a refused write must leave nothing";
}

TEST(Audio, WriteWavIntoMissingFolderFailsAndLeavesNothing) {
  const fs::path dir = test::scratchDir("audio-missing");
  const AudioBuffer a = fromDouble({0.0, 0.5}, 16000, 1, SampleEncoding::Pcm16);
  EXPECT_THROW(writeWav(dir / "no" / "such" / "x.wav", a), SystemError);
  EXPECT_EQ(dirEntries(dir), 0u);
}

TEST(AudioOddInputs, EightBitWavReadsAsExactPcm16) {
  const AudioBuffer a = readAudio(test::fixture("audio/pcm_u8_mono_8k.wav"));
  EXPECT_EQ(a.encoding, SampleEncoding::Pcm16);
  EXPECT_EQ(a.sampleRate, 8000);
  EXPECT_EQ(a.channels, 1);
  ASSERT_EQ(a.frames(), 400);
  for (int i = 0; i < 400; ++i) {
    const int s8 = ((i * 37) & 0xFF) - 128;  // the generator's formula
    ASSERT_EQ(a.pcm[i], s8 * (1 << 24)) << "frame " << i;
  }
}

TEST(AudioOddInputs, MonoEightKilohertzFlacReadsExactly) {
  const AudioBuffer a = readAudio(test::fixture("audio/flac16_mono_8k.flac"));
  EXPECT_EQ(a.encoding, SampleEncoding::Pcm16);
  EXPECT_EQ(a.sampleRate, 8000);
  EXPECT_EQ(a.channels, 1);
  ASSERT_EQ(a.frames(), 2000);
  for (uint32_t i = 0; i < 2000; ++i) {
    const auto expected = static_cast<int32_t>(((i * 2654435761u) >> 16) << 16);
    ASSERT_EQ(a.pcm[i], expected) << "frame " << i;
  }
}

void expectInputError(const fs::path& path, const std::string& phrase) {
  try {
    readAudio(path);
    FAIL() << path << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, path.string());
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
  }
}

TEST(AudioOddInputs, ClearErrorsNamingTheFile) {
  expectInputError(test::fixture("audio/zero_frames.wav"), "no samples");
  expectInputError(test::fixture("audio/truncated_header.wav"), "not a readable audio file");
  expectInputError(test::fixture("audio/not_audio.wav"), "not a readable audio file");
  expectInputError(test::fixture("audio/vorbis_lossy.ogg"), "unsupported sample encoding");
  // Regression (fuzz/wav_fuzzer): a FLAC header of unknown length (SF_COUNT_MAX
  // frames) made the buffer's size overflow: an uncaught std::length_error.
  expectInputError(test::fixture("audio/flac_header_unknown_length.flac"), "number of frames");
  expectInputError(test::fixture("audio/does_not_exist.wav"), "not found");
  expectInputError(test::fixture("audio"), "folder");
}

// Issue 17, item 3: NaN and Inf samples were copied into clips. A float file
// holding one is an input error naming the file and the first one's time.
TEST(ReadAudio, NonFiniteSamplesAreAnInputErrorNamingFileAndTime) {
  const fs::path dir = test::scratchDir("audio-nonfinite");
  struct Case {
    const char* name;
    float value;
    const char* says;
  };
  const Case cases[] = {{"nan.wav", std::nanf(""), "NaN"},
                        {"inf.wav", std::numeric_limits<float>::infinity(), "+Inf"},
                        {"minus_inf.wav", -std::numeric_limits<float>::infinity(), "-Inf"}};
  const int rate = 8000;
  for (const Case& c : cases) {
    // Stereo; the first bad sample is frame 12000 (1.5 s), channel 1; a second one comes later.
    std::vector<float> samples(2 * 16000, 0.25f);
    samples[2 * 12000 + 1] = c.value;
    samples[2 * 15000] = c.value;
    const fs::path path = dir / c.name;
    test::writeFloatWav(path, samples, rate, 2);
    try {
      readAudio(path);
      ADD_FAILURE() << c.name << ": read without error";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(e.where().file, path.string()) << m;
      EXPECT_NE(m.find(std::string("non-finite sample: ") + c.says + " at 1.500000 s"), std::string::npos)
          << m;
      EXPECT_NE(m.find("sample frame 12000, channel 1"), std::string::npos) << m;
    }
  }
  // The same files with finite samples read (the check is not a false alarm).
  std::vector<float> fine(2 * 16000, 0.25f);
  test::writeFloatWav(dir / "finite.wav", fine, rate, 2);
  EXPECT_EQ(readAudio(dir / "finite.wav").frames(), 16000);
}

std::vector<uint8_t> fileBytes(const fs::path& path) {
  const std::string s = readFile(path);
  return std::vector<uint8_t>(s.begin(), s.end());
}

// The fuzzer's entry (sf_open_virtual) decodes exactly what the file reader does.
TEST(AudioFromMemory, SameSamplesAsFromTheFile) {
  for (const char* f : {"audio/pcm_u8_mono_8k.wav", "audio/flac16_mono_8k.flac"}) {
    const fs::path path = test::fixture(f);
    const AudioBuffer fromFile = readAudio(path);
    const AudioBuffer fromMemory = readAudioFromMemory(fileBytes(path), "memory");
    EXPECT_EQ(fromMemory.encoding, fromFile.encoding) << f;
    EXPECT_EQ(fromMemory.sampleRate, fromFile.sampleRate) << f;
    EXPECT_EQ(fromMemory.channels, fromFile.channels) << f;
    EXPECT_TRUE(fromMemory.pcm == fromFile.pcm) << f;
  }
}

TEST(AudioFromMemory, SameErrorsNamingTheGivenName) {
  for (const auto& [f, phrase] : std::vector<std::pair<const char*, std::string>>{
           {"audio/zero_frames.wav", "no samples"},
           {"audio/truncated_header.wav", "not a readable audio file"},
           {"audio/not_audio.wav", "not a readable audio file"},
           {"audio/vorbis_lossy.ogg", "unsupported sample encoding"}}) {
    try {
      readAudioFromMemory(fileBytes(test::fixture(f)), "memory.wav");
      ADD_FAILURE() << f << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "memory.wav");
      EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(readAudioFromMemory({}, "empty.wav"), InputError);
}

}  // namespace
}  // namespace fala::media
