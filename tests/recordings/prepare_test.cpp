// `fala recordings prepare`: raw takes (a camera's video with its sound, or a
// sound file) → the recordings folder the stimulus builder reads.
#include "fala/recordings/prepare.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/media/audio.h"
#include "fala/media/clip.h"
#include "fala/media/clip_reader.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/tts.h"

#include "support/test_support.h"

namespace fala::recordings {
namespace {

namespace fs = std::filesystem;

std::string protocolText(bool video) {
  std::string t = R"([study]
id = "own-speaker"
title = "recordings prepare test"
seed = 3

[carrier]
text = "Eu falo"
transcription = "ew ˈfalʊ"

[[items]]
id = "papa"
orthography = "PAPA"
transcription = "ˈpapɐ"

[[items]]
id = "lala"
orthography = "LALA"
transcription = "ˈlalɐ"

[speech]
source = "recordings"

[speech.recordings]
folder = "rec"

[noise]
snrs_db = [0]

[[conditions]]
id = "audio"
kind = "audio-only"
still = "blank"
)";
  if (video) t += "\n[[conditions]]\nid = \"video\"\nkind = \"video\"\nfps = 25\nsize = \"160x120\"\n";
  return t;
}

stimuli::Protocol writeProtocol(const fs::path& dir, bool video) {
  test::writeText(dir / "study.toml", protocolText(video));
  return stimuli::loadProtocol(dir / "study.toml");
}

// A take as a lab records it: quiet, a clap at clap_s (if any), quiet, the
// phrase spoken by another voice than the aligner's reference, quiet.
struct Take {
  media::AudioBuffer audio;
  phonetics::Transcription truth;  ///< the phrase's phones on the take's clock
};

constexpr double kClap_s = 0.5;
constexpr double kSpeech_s = 1.2;

Take makeTake(const stimuli::Protocol& p, const std::string& id, bool clap, double speech_s = kSpeech_s) {
  stimuli::TtsSettings voice = p.speech.tts;
  voice.variant = "f2";
  voice.rate_wpm = 155;
  const stimuli::SpokenPhrase phrase = stimuli::speakPhrase(p.carrier, *p.findItem(id), voice);
  const int rate = phrase.audio.sampleRate;
  std::vector<double> x(static_cast<size_t>(speech_s * rate), 0.0);
  if (clap) {  // a hand clap: broadband, sudden, decaying within ~40 ms
    std::mt19937_64 g(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int n = 0; n < rate / 20; ++n)
      x[static_cast<size_t>(kClap_s * rate) + static_cast<size_t>(n)] =
          0.9 * u(g) * std::exp(-n / (0.008 * rate));
  }
  const std::vector<double> speech = phrase.audio.mono();
  for (double s : speech) x.push_back(0.8 * s);
  x.resize(x.size() + static_cast<size_t>(0.5 * rate), 0.0);
  std::mt19937_64 g(5);
  std::normal_distribution<double> noise(0, 0.001);
  for (double& s : x) s += noise(g);
  Take take;
  take.audio = media::fromDouble(x, rate, 1, media::SampleEncoding::Pcm16);
  take.truth = phrase.transcription;
  for (auto& ph : take.truth.phones) ph.start_s += speech_s, ph.end_s += speech_s;
  return take;
}

// A 320x180 (16:9) 30-fps camera video: red = frame index, green = column (x · 255 / 319).
void writeCameraVideo(const fs::path& path, const media::AudioBuffer& audio) {
  media::VideoFormat f;
  f.width = 320;
  f.height = 180;
  f.fps = {30, 1};
  media::ClipWriter w(path, f, audio);
  for (int64_t n = 0; n < w.framesExpected(); ++n) {
    std::vector<uint8_t> rgba(320 * 180 * 4);
    for (int y = 0; y < 180; ++y)
      for (int xx = 0; xx < 320; ++xx) {
        uint8_t* px = &rgba[(static_cast<size_t>(y) * 320 + static_cast<size_t>(xx)) * 4];
        px[0] = static_cast<uint8_t>(n);
        px[1] = static_cast<uint8_t>(xx * 255 / 319);
        px[2] = 128;
        px[3] = 255;
      }
    w.writeFrame(rgba);
  }
  w.finish();
}

std::vector<double> boundaries(const phonetics::Transcription& t) {
  std::vector<double> out;
  const phonetics::Phone* last = nullptr;
  for (const auto& p : t.phones)
    if (!p.isPause()) out.push_back(p.start_s), last = &p;
  out.push_back(last->end_s);
  return out;
}

TEST(RecordingsPrepare, CameraTakesBecomeTheFolderTheBuilderReads) {
  const fs::path dir = test::scratchDir("rec-prepare");
  const stimuli::Protocol p = writeProtocol(dir, true);
  fs::create_directories(dir / "raw");
  std::map<std::string, Take> takes;
  for (const std::string id : {"papa", "lala"}) {
    takes[id] = makeTake(p, id, id == "papa");  // papa with a clap, lala without
    writeCameraVideo(dir / "raw" / (id + ".mkv"), takes[id].audio);
  }
  const auto reports = prepareRecordings(p, dir / "raw", dir / "rec");
  ASSERT_EQ(reports.size(), 2u);
  for (const TakeReport& r : reports) {
    SCOPED_TRACE(r.raw.itemId);
    const Take& take = takes[r.raw.itemId];
    // The start: the clap where there is one, the carrier onset within 15 ms.
    if (r.raw.itemId == "papa") {
      ASSERT_TRUE(r.timing.clap.has_value());
      EXPECT_NEAR(r.timing.clap->peak_s, kClap_s, 0.005);
      EXPECT_GT(r.cutFrom_s, r.timing.clap->end_s);  // the clap is cut away
    } else {
      EXPECT_FALSE(r.timing.clap.has_value());
    }
    EXPECT_NEAR(r.timing.speechStart_s, kSpeech_s, 0.015);
    // The sound: the take's own samples from the cut on.
    const media::AudioBuffer wav = media::readAudio(dir / "rec" / (r.raw.itemId + ".wav"));
    const auto first = static_cast<int64_t>(std::llround(r.cutFrom_s * wav.sampleRate));
    ASSERT_GT(wav.frames(), 0);
    for (int64_t n = 0; n < wav.frames(); n += 997)
      ASSERT_EQ(wav.pcm[static_cast<size_t>(n)], take.audio.pcm[static_cast<size_t>(first + n)]) << n;
    // The TextGrid: the phrase's boundaries within 20 ms (median) of the truth.
    const phonetics::Transcription grid =
        phonetics::readTranscription(dir / "rec" / (r.raw.itemId + ".TextGrid"));
    const auto got = boundaries(grid), want = boundaries(take.truth);
    ASSERT_EQ(got.size(), want.size());
    std::vector<double> errors;
    for (size_t k = 0; k < got.size(); ++k) errors.push_back(std::abs(got[k] + r.cutFrom_s - want[k]));
    std::sort(errors.begin(), errors.end());
    EXPECT_LE(errors[errors.size() / 2], 0.020);
    ASSERT_EQ(grid.words.size(), 3u);
    EXPECT_EQ(grid.words[2].text, p.findItem(r.raw.itemId)->orthography);
    // The video: 160x120 at 25 fps, cropped to 4:3 (240x180 at x = 40) and scaled,
    // frame k showing the camera's latest frame at or before cut + k / 25.
    ASSERT_TRUE(r.video.has_value());
    EXPECT_EQ(r.video->cropX, 40);
    EXPECT_EQ(r.video->cropWidth, 240);
    media::ClipReader clip(dir / "rec" / (r.raw.itemId + ".mkv"));
    EXPECT_EQ(clip.info().width, 160);
    EXPECT_EQ(clip.info().height, 120);
    EXPECT_EQ(clip.info().fps, (media::FrameRate{25, 1}));
    EXPECT_EQ(clip.info().frameCount, media::framesCovering(wav, media::FrameRate{25, 1}));
    EXPECT_TRUE(clip.readAudio().pcm == wav.pcm);
    media::VideoFrame f;
    for (int64_t k = 0; clip.nextFrame(f); ++k) {
      const auto source = static_cast<int>(std::floor((r.cutFrom_s + k / 25.0) * 30 + 1e-9));
      ASSERT_NEAR(f.rgba[(60 * 160 + 80) * 4], source, 1) << "frame " << k;
      EXPECT_NEAR(f.rgba[(60 * 160 + 0) * 4 + 1], 40 * 255 / 319, 6);     // left edge: column 40
      EXPECT_NEAR(f.rgba[(60 * 160 + 159) * 4 + 1], 279 * 255 / 319, 6);  // right edge: column 279
    }
  }
  // The stimulus builder takes the folder as it is.
  const auto speech = stimuli::prepareSpeech(p, dir / "speech");
  EXPECT_EQ(speech.size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "rec" / "prepare-log.txt"));
}

TEST(RecordingsPrepare, SeparateSoundFileIsSynchronisedByTheClaps) {
  const fs::path dir = test::scratchDir("rec-prepare-sync");
  const stimuli::Protocol p = writeProtocol(dir, true);
  fs::create_directories(dir / "raw");
  for (const std::string id : {"papa", "lala"}) {
    const Take take = makeTake(p, id, true);
    media::writeWav(dir / "raw" / (id + ".wav"), take.audio);
    // The camera started 0.3 s later than the recorder: its sound is the take minus its first 0.3 s.
    const auto skip = static_cast<size_t>(0.3 * take.audio.sampleRate);
    media::AudioBuffer camera = take.audio;
    camera.pcm.erase(camera.pcm.begin(), camera.pcm.begin() + static_cast<ptrdiff_t>(skip));
    writeCameraVideo(dir / "raw" / (id + ".mkv"), camera);
  }
  const auto reports = prepareRecordings(p, dir / "raw", dir / "rec");
  for (const TakeReport& r : reports) {
    ASSERT_TRUE(r.videoOffset_s.has_value());
    EXPECT_NEAR(*r.videoOffset_s, 0.3, 0.001);
    media::ClipReader clip(dir / "rec" / (r.raw.itemId + ".mkv"));
    media::VideoFrame f;
    ASSERT_TRUE(clip.nextFrame(f));
    const auto source = static_cast<int>(std::floor((r.cutFrom_s - 0.3) * 30 + 1e-9));
    EXPECT_NEAR(f.rgba[(60 * 160 + 80) * 4], source, 1);
  }
}

// Bad inputs: each is an input error naming the file and what is wrong.
void expectError(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(RecordingsPrepare, BadTakesAreRefusedNamingTheFile) {
  const fs::path dir = test::scratchDir("rec-prepare-bad");
  const stimuli::Protocol p = writeProtocol(dir, false);
  const fs::path raw = dir / "raw";
  fs::create_directories(raw);
  media::writeWav(raw / "papa.wav", makeTake(p, "papa", false).audio);
  // A take that starts mid-phrase: no lead-in, no clap, no onset to find.
  media::writeWav(raw / "lala.wav", makeTake(p, "lala", false, 0.0).audio);
  expectError([&] { prepareRecordings(p, raw, dir / "rec"); }, {"lala.wav", "no carrier onset"});
  // A silent take.
  media::writeWav(raw / "lala.wav",
                  media::fromDouble(std::vector<double>(22050, 0.0), 22050, 1, media::SampleEncoding::Pcm16));
  expectError([&] { prepareRecordings(p, raw, dir / "rec"); }, {"lala.wav", "no speech found"});
  fs::remove(raw / "lala.wav");
  // A sound file sampled too low for the aligner.
  media::writeWav(raw / "lala.wav",
                  media::fromDouble(std::vector<double>(8000, 0.0), 8000, 1, media::SampleEncoding::Pcm16));
  expectError([&] { prepareRecordings(p, raw, dir / "rec"); }, {"lala.wav", "8000 Hz"});
  fs::remove(raw / "lala.wav");
  // A video FFmpeg cannot read.
  test::writeText(raw / "lala.mp4", "this is not a video");
  expectError([&] { prepareRecordings(p, raw, dir / "rec"); }, {"lala.mp4"});
  fs::remove(raw / "lala.mp4");
  // A take with no text (no such item), and an item without a take: both listed at once.
  media::writeWav(raw / "zuzu.wav", makeTake(p, "papa", false).audio);
  expectError([&] { findRawTakes(p, raw); },
              {"zuzu.wav", "no text for this take", "item \"lala\"", "no take"});
}

TEST(RecordingsPrepare, CommandPrintsWhatItDidAndExitsTwoOnBadInput) {
  const fs::path dir = test::scratchDir("rec-prepare-cli");
  const stimuli::Protocol p = writeProtocol(dir, true);
  fs::create_directories(dir / "raw");
  for (const std::string id : {"papa", "lala"}) {
    const Take take = makeTake(p, id, false);
    writeCameraVideo(dir / "raw" / (id + ".mkv"), take.audio);
  }
  const auto ok = test::runFala({"recordings", "prepare", (dir / "raw").string(), "-o",
                                 (dir / "rec").string(), "--protocol", (dir / "study.toml").string()});
  ASSERT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_NE(ok.out.find("papa: papa.mkv"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("cropped to 240x180 at (40, 0), scaled x0.667 to 160x120"), std::string::npos)
      << ok.out;
  EXPECT_NE(ok.out.find("30.000 fps to 25.000 fps"), std::string::npos) << ok.out;
  // The stimulus set builds from the folder as prepared, video condition included, and verifies.
  const auto built =
      test::runFala({"stimuli", "build", (dir / "study.toml").string(), "-o", (dir / "set").string()});
  ASSERT_EQ(built.exitCode, 0) << built.err;
  EXPECT_TRUE(fs::exists(dir / "set" / "papa_0_video.mkv"));
  const auto verified = test::runFala({"stimuli", "verify", (dir / "set").string()});
  EXPECT_EQ(verified.exitCode, 0) << verified.out;
  test::writeText(dir / "raw" / "papa.mkv", "garbage");
  const auto bad = test::runFala({"recordings", "prepare", (dir / "raw").string(), "-o",
                                  (dir / "rec2").string(), "--protocol", (dir / "study.toml").string()});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("papa.mkv"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace fala::recordings
