// The whole audio set of a small protocol: TTS speech, one global gain,
// SNRs measured on the masters, and the recordings path giving the same audio.
#include "fala/stimuli/audio_set.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fala/core/files.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/stimuli/protocol.h"

#include "support/test_support.h"

namespace fala::stimuli {
namespace {

TEST(AudioSet, MinimalProtocolWithTheBuiltInSpeaker) {
  const Protocol p = loadProtocol(test::fixture("protocols/minimal.toml"));
  const auto dir = test::scratchDir("audioset");
  AudioSet set(p, prepareSpeech(p, dir / "speech"));
  ASSERT_EQ(set.itemCount(), 2u);
  EXPECT_TRUE(std::filesystem::exists(dir / "speech" / "lhalha.TextGrid"));
  const double limit = std::pow(10.0, p.levels.peakLimit_dbfs / 20);
  for (size_t i = 0; i < set.itemCount(); ++i)
    for (size_t j = 0; j < set.snrCount(); ++j) {
      const AudioStimulus a = set.render(i, j);
      EXPECT_EQ(a.record.globalGain, set.globalGain());
      EXPECT_NEAR(a.record.masterSnr_db, p.noise.snrs_db[j], 0.05);
      EXPECT_EQ(a.master.encoding, media::SampleEncoding::Pcm24);
      EXPECT_EQ(a.master.sampleRate, 22050);
      EXPECT_EQ(a.record.speechOffset, static_cast<int64_t>(std::llround(0.3 * 22050)));
      for (double v : a.master.toDouble()) ASSERT_LE(std::fabs(v), limit);
      EXPECT_EQ(set.render(i, j).master.pcm, a.master.pcm);  // deterministic
      // fixed-speech at −30 dBFS: the speech level is the same in every file.
      EXPECT_NEAR(a.record.speechRms_dbfs, -30 + 20 * std::log10(set.globalGain()), 1e-6);
    }
  EXPECT_NE(set.render(0, 0).record.seed, set.render(1, 0).record.seed);
}

TEST(AudioSet, RecordingsGiveTheSameAudioAsTheSameSpeechFromTts) {
  const auto dir = test::scratchDir("audioset-rec");
  const Protocol tts = loadProtocol(test::fixture("protocols/minimal.toml"));
  AudioSet fromTts(tts, prepareSpeech(tts, dir / "recordings"));  // the TTS output becomes the "recordings"
  std::string text = readFile(test::fixture("protocols/minimal.toml"));
  text.replace(text.find("source = \"tts\""), 14,
               "source = \"recordings\"\n[speech.recordings]\nfolder = \"recordings\"");
  text.replace(text.find("[speech.tts]\nvoice = \"pt-br\"\n"), 28, "");
  test::writeText(dir / "rec.toml", text);
  const Protocol rec = loadProtocol(dir / "rec.toml");
  ASSERT_EQ(rec.speech.source, SpeechSource::Recordings);
  AudioSet fromFiles(rec, prepareSpeech(rec, dir / "unused"));
  EXPECT_EQ(fromFiles.globalGain(), fromTts.globalGain());
  EXPECT_EQ(fromFiles.render(1, 1).master.pcm, fromTts.render(1, 1).master.pcm);
}

TEST(AudioSet, EveryInconsistentRecordingIsListedAtOnce) {
  const auto dir = test::scratchDir("audioset-bad");
  const Protocol tts = loadProtocol(test::fixture("protocols/minimal.toml"));
  prepareSpeech(tts, dir / "recordings");
  // Both TextGrids lose their words tier: the logatome cannot be found in either.
  for (const char* id : {"papa", "lhalha"}) {
    phonetics::Transcription t =
        phonetics::readTranscription(dir / "recordings" / (std::string(id) + ".TextGrid"));
    t.words.clear();
    phonetics::writeTextGrid(t, dir / "recordings" / (std::string(id) + ".TextGrid"));
  }
  std::string text = readFile(test::fixture("protocols/minimal.toml"));
  text.replace(text.find("source = \"tts\""), 14,
               "source = \"recordings\"\n[speech.recordings]\nfolder = \"recordings\"");
  test::writeText(dir / "rec.toml", text);
  const Protocol rec = loadProtocol(dir / "rec.toml");
  try {
    prepareSpeech(rec, dir / "unused");
    FAIL() << "expected the unusable recordings to be listed";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.where().key, "speech.recordings");
    EXPECT_NE(m.find("2 recordings are unusable"), std::string::npos) << m;
    EXPECT_NE(m.find("papa.TextGrid"), std::string::npos) << m;
    EXPECT_NE(m.find("lhalha.TextGrid"), std::string::npos) << m;
  }
}

TEST(AudioSet, SpeakerErrorsNameTheProtocolAndTheItem) {
  std::string text = readFile(test::fixture("protocols/minimal.toml"));
  text.replace(text.find("\"ˈʎaʎɐ\""), std::string("\"ˈʎaʎɐ\"").size(),
               "\"ˈʎaŋɐ\"");  // no espeak phoneme for [ŋ]
  const auto dir = test::scratchDir("audioset-tts");
  test::writeText(dir / "p.toml", text);
  const Protocol p = loadProtocol(dir / "p.toml");
  try {
    prepareSpeech(p, dir / "speech");
    FAIL() << "expected an error for [ŋ]";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, (dir / "p.toml").string());
    EXPECT_EQ(e.where().line, 16);  // the [[items]] entry of lhalha
    EXPECT_NE(std::string(e.what()).find("[ŋ]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fala::stimuli
