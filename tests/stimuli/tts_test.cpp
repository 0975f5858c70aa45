// The built-in speaker: espeak-ng must speak exactly the phones asked for.
#include "fala/stimuli/tts.h"

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/stimuli/logatome.h"
#include "fala/stimuli/protocol.h"

#include "support/test_support.h"

namespace fala::stimuli {
namespace {

const Protocol& demo() {
  static const Protocol p = loadProtocol(test::sourceDir() / "protocols" / "demo.toml");
  return p;
}

TEST(Tts, PhonemeInputPutsStressBeforeTheVowel) {
  const Protocol& p = demo();
  std::vector<PhonemicWord> words = p.carrier.transcription.words;
  words.push_back(p.findItem("lhalha")->transcription.words[0]);
  EXPECT_EQ(espeakPhonemeInput(words, {}), "[[ew f'alU l^'al^&]]");
  EXPECT_THROW(espeakMnemonic("ŋ", {}), InputError);
}

TEST(Tts, AllDemoLogatomesAreSpokenAsAsked) {
  const Protocol& p = demo();
  for (const Item& item : p.items) {
    SCOPED_TRACE(item.id);
    const SpokenPhrase phrase = speakPhrase(p.carrier, item, p.speech.tts);  // throws on any difference
    EXPECT_EQ(phrase.audio.sampleRate, 22050);
    EXPECT_EQ(phrase.audio.channels, 1);
    ASSERT_GT(phrase.audio.frames(), 22050 / 2);
    const auto& phones = phrase.transcription.phones;
    std::vector<std::string> spoken;
    for (const auto& ph : phones)
      if (!ph.isPause()) spoken.push_back(ph.ipa);
    std::vector<std::string> asked = p.carrier.transcription.phoneSequence();
    for (const auto& s : item.transcription.phoneSequence()) asked.push_back(s);
    EXPECT_EQ(spoken, asked);
    // Timings: contiguous, increasing, inside the audio.
    EXPECT_EQ(phones.front().start_s, 0.0);
    for (size_t i = 0; i < phones.size(); ++i) {
      EXPECT_GT(phones[i].end_s, phones[i].start_s);
      if (i) {
        EXPECT_DOUBLE_EQ(phones[i].start_s, phones[i - 1].end_s);
      }
    }
    EXPECT_LE(phones.back().end_s, phrase.audio.duration_s() + 1e-12);
    // Words: the carrier's words and the logatome, in order.
    ASSERT_EQ(phrase.transcription.words.size(), 3u);
    EXPECT_EQ(phrase.transcription.words[0].text, "Eu");
    EXPECT_EQ(phrase.transcription.words[2].text, item.orthography);
    const PhraseSegments s = findPhraseSegments(phrase.transcription, item, LogatomeWordRule::Match,
                                                phrase.audio.sampleRate, phrase.audio.frames());
    EXPECT_GT(s.logatome.length(), 22050 / 5);  // a logatome lasts more than 0.2 s
    EXPECT_LT(s.carrier.end, s.logatome.start + 1);
  }
}

TEST(Tts, AMnemonicEspeakDoesNotKnowIsCaught) {
  // "W" is no pt mnemonic: espeak-ng drops it and the rest of the word, silently.
  const EspeakOutput out = synthesizeEspeak("[[p'aWp&]]", TtsSettings{});
  const auto phones = phonesFromEvents(out);
  try {
    compareSpokenPhones("papa", {"p", "a", "p", "ɐ"}, phones);
    FAIL() << "espeak's dropped phones were not caught";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("papa"), std::string::npos) << m;
    EXPECT_NE(m.find("asked [p a p ɐ]"), std::string::npos) << m;
    EXPECT_NE(m.find("spoken [p a]"), std::string::npos) << m;
  }
}

TEST(Tts, SubstitutedPhoneIsCaught) {
  const auto phones = phonesFromEvents(synthesizeEspeak("[[p'ap&]]", TtsSettings{}));
  EXPECT_NO_THROW(compareSpokenPhones("papa", {"p", "a", "p", "ɐ"}, phones));
  EXPECT_THROW(compareSpokenPhones("papa", {"p", "a", "b", "ɐ"}, phones), InputError);
  EXPECT_THROW(compareSpokenPhones("papa", {"p", "a", "p"}, phones), InputError);
}

TEST(Tts, UnknownVoiceIsAnInputError) {
  TtsSettings settings;
  settings.voice = "xx-nowhere";
  EXPECT_THROW(synthesizeEspeak("[[p'ap&]]", settings), InputError);
}

TEST(Tts, WritesWavAndTextGridThatReadBack) {
  const Protocol& p = demo();
  const Item& item = *p.findItem("xaxa");
  const SpokenPhrase phrase = speakPhrase(p.carrier, item, p.speech.tts);
  const auto dir = test::scratchDir("tts");
  writeSpokenPhrase(phrase, dir, item.id);
  const media::AudioBuffer audio = media::readAudio(dir / "xaxa.wav");
  EXPECT_EQ(audio.pcm, phrase.audio.pcm);
  EXPECT_EQ(audio.sampleRate, 22050);
  const phonetics::Transcription t = phonetics::readTranscription(dir / "xaxa.TextGrid");
  const PhraseSegments read = findPhraseSegments(t, item, LogatomeWordRule::Last, 22050, audio.frames());
  const PhraseSegments made =
      findPhraseSegments(phrase.transcription, item, LogatomeWordRule::Last, 22050, audio.frames());
  EXPECT_EQ(read.logatome.start, made.logatome.start);
  EXPECT_EQ(read.logatome.end, made.logatome.end);
}

}  // namespace
}  // namespace fala::stimuli
