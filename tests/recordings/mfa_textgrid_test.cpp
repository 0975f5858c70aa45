// TextGrids from the Montreal Forced Aligner as they come: multi-speaker tier
// names ("S1 - phones"), spn, diphthongs written as one label ("ew"), and the
// protocol keys that name the tiers.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/media/audio.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/protocol.h"

#include "support/test_support.h"

namespace fala::recordings {
namespace {

namespace fs = std::filesystem;

struct Interval {
  double a, b;
  std::string label;
};

std::string tier(const std::string& name, const std::vector<Interval>& intervals, int index) {
  std::string t = "    item [" + std::to_string(index) +
                  "]:\n        class = \"IntervalTier\"\n        name = \"" + name +
                  "\"\n        xmin = 0\n        xmax = 1.6\n        intervals: size = " +
                  std::to_string(intervals.size()) + "\n";
  for (size_t k = 0; k < intervals.size(); ++k) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "        intervals [%zu]:\n            xmin = %.3f\n            xmax = %.3f\n"
                  "            text = \"%s\"\n",
                  k + 1, intervals[k].a, intervals[k].b, intervals[k].label.c_str());
    t += line;
  }
  return t;
}

// MFA's layout: per speaker a words and a phones tier; the logatome out of
// MFA's dictionary is "spn" in the phones tier (when `unknown`).
std::string mfaTextGrid(const std::vector<std::string>& speakers, bool unknown) {
  const std::vector<Interval> words = {
      {0, 0.15, ""}, {0.15, 0.35, "eu"}, {0.35, 0.8, "falo"}, {0.8, 1.45, "papa"}, {1.45, 1.6, ""}};
  std::vector<Interval> phones = {{0, 0.15, ""},    {0.15, 0.35, "ew"}, {0.35, 0.45, "f"},
                                  {0.45, 0.6, "a"}, {0.6, 0.7, "l"},    {0.7, 0.8, "ʊ"}};
  if (unknown)
    phones.push_back({0.8, 1.45, "spn"});
  else
    for (const Interval& i :
         std::vector<Interval>{{0.8, 0.95, "p"}, {0.95, 1.15, "a"}, {1.15, 1.3, "p"}, {1.3, 1.45, "ɐ"}})
      phones.push_back(i);
  phones.push_back({1.45, 1.6, ""});
  std::string t =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = 1.6\ntiers? <exists>\n"
      "size = " +
      std::to_string(2 * speakers.size()) + "\nitem []:\n";
  int index = 1;
  for (const std::string& s : speakers) {
    t += tier(s + " - words", words, index++);
    t += tier(s + " - phones", phones, index++);
  }
  return t;
}

TEST(MfaTextGrids, OneSpeakersTiersAreFoundAndDiphthongsSplit) {
  const phonetics::Transcription t =
      phonetics::parseTranscription(mfaTextGrid({"S1"}, false), "mfa.TextGrid");
  ASSERT_GE(t.phones.size(), 3u);
  EXPECT_EQ(t.phones[1].ipa, "e");  // "ew" is [e] then [w], each half of the interval
  EXPECT_EQ(t.phones[2].ipa, "w");
  EXPECT_DOUBLE_EQ(t.phones[1].start_s, 0.15);
  EXPECT_NEAR(t.phones[1].end_s, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(t.phones[2].end_s, 0.35);
  ASSERT_EQ(t.words.size(), 3u);
  EXPECT_EQ(t.words[2].text, "papa");
  // Other IPA diphthongs MFA writes as one phone; a label of two vowels is no diphthong.
  const auto& inventory = phonetics::Inventory::brazilianPortuguese();
  for (const char* label : {"aj", "ej", "ow", "ɐ̃w̃", "õj̃", "wa"})
    EXPECT_TRUE(inventory.expand(label)) << label;
  EXPECT_EQ(inventory.expand("ɐ̃w̃")->at(1)->ipa, "w̃");
  EXPECT_FALSE(inventory.expand("ae"));
  EXPECT_FALSE(inventory.expand("pa"));
}

TEST(MfaTextGrids, SpokenNoiseIsAPauseAndTheWordsTierKeepsTheLogatome) {
  const phonetics::Transcription t = phonetics::parseTranscription(mfaTextGrid({"S1"}, true), "mfa.TextGrid");
  EXPECT_TRUE(t.phones.back().isPause());
  EXPECT_NEAR(t.phones.back().start_s, 0.8, 1e-12);  // spn and the final silence merge into one pause
  EXPECT_EQ(t.words.back().text, "papa");
}

TEST(MfaTextGrids, TwoSpeakersNeedTheTierNamedAndTheProtocolKeyNamesIt) {
  const std::string grid = mfaTextGrid({"S1", "S2"}, false);
  try {
    phonetics::parseTranscription(grid, "two.TextGrid");
    ADD_FAILURE() << "two speakers' phone tiers were taken without a name";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("S2 - phones"), std::string::npos) << e.what();
  }
  // The protocol's [speech.recordings] phone_tier / word_tier reach the builder's reader.
  const fs::path dir = test::scratchDir("mfa-protocol");
  fs::create_directories(dir / "rec");
  test::writeText(dir / "rec" / "papa.TextGrid", grid);
  std::vector<double> tone(static_cast<size_t>(1.6 * 16000));
  for (size_t n = 0; n < tone.size(); ++n) tone[n] = 0.1 * std::sin(0.2 * static_cast<double>(n));
  media::writeWav(dir / "rec" / "papa.wav", media::fromDouble(tone, 16000, 1, media::SampleEncoding::Pcm16));
  const std::string protocol = R"([study]
id = "mfa"
title = "MFA TextGrids"
seed = 1

[carrier]
text = "Eu falo"
transcription = "ew ˈfalʊ"

[[items]]
id = "papa"
orthography = "papa"
transcription = "ˈpapɐ"

[speech]
source = "recordings"

[speech.recordings]
folder = "rec"
phone_tier = "S2 - phones"
word_tier = "S2 - words"

[noise]
snrs_db = [0]

[[conditions]]
id = "audio"
kind = "audio-only"
still = "blank"
)";
  test::writeText(dir / "study.toml", protocol);
  const stimuli::Protocol p = stimuli::loadProtocol(dir / "study.toml");
  EXPECT_EQ(p.speech.recordings.phoneTier, "S2 - phones");
  const auto speech = stimuli::prepareSpeech(p, dir / "speech");
  ASSERT_EQ(speech.size(), 1u);
  EXPECT_EQ(speech[0].transcription.words.back().text, "papa");
  EXPECT_EQ(speech[0].segments.logatome.start, static_cast<int64_t>(0.8 * 16000));
}

}  // namespace
}  // namespace fala::recordings
