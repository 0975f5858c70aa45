// TextGrid writer: round trip through the reader, words tier, Praat escaping,
// atomic output.
#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/phonetics/transcription_io.h"

#include "support/test_support.h"

namespace fala::phonetics {
namespace {

Transcription sample() {
  Transcription t;
  // Times that are not short decimals, to test that %.17g round-trips doubles.
  const std::vector<std::string> ipa = {kPause, "tʃ", "ɐ̃", "w̃", "ʎ", "ɪ", kPause};
  double t_s = 0.0;
  for (size_t i = 0; i < ipa.size(); ++i) {
    const double d = 0.1 / 3.0 + 0.0123456789 * static_cast<double>(i);
    t.phones.push_back(Phone{ipa[i], t_s, t_s + d});
    t_s += d;
  }
  t.words = {{"tchau \"ãw̃\"", t.phones[1].start_s, t.phones[3].end_s},
             {"lhe", t.phones[4].start_s, t.phones[5].end_s}};
  return t;
}

TEST(PhoneticsWriter, RoundTripKeepsPhonesTimesAndWords) {
  const Transcription in = sample();
  const Transcription out = parseTranscription(formatTextGrid(in), "roundtrip.TextGrid");
  ASSERT_EQ(out.phones.size(), in.phones.size());
  for (size_t i = 0; i < in.phones.size(); ++i) {
    EXPECT_EQ(out.phones[i].ipa, in.phones[i].ipa);
    EXPECT_NEAR(out.phones[i].start_s, in.phones[i].start_s, 1e-12);
    EXPECT_NEAR(out.phones[i].end_s, in.phones[i].end_s, 1e-12);
  }
  ASSERT_EQ(out.words.size(), 2u);
  EXPECT_EQ(out.words[0].text, in.words[0].text);
  EXPECT_NEAR(out.words[1].end_s, in.words[1].end_s, 1e-12);
}

TEST(PhoneticsWriter, LongFormatWithPausesAsEmptyText) {
  const std::string tg = formatTextGrid(sample());
  EXPECT_EQ(tg.rfind("File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n", 0), 0u);
  EXPECT_NE(tg.find("name = \"phones\""), std::string::npos);
  EXPECT_NE(tg.find("name = \"words\""), std::string::npos);
  EXPECT_NE(tg.find("text = \"\" "), std::string::npos);
  EXPECT_EQ(tg.find("\"sil\""), std::string::npos);
  EXPECT_NE(tg.find("\"tchau \"\"ãw̃\"\"\""), std::string::npos);
  Transcription noWords = sample();
  noWords.words.clear();
  const std::string one = formatTextGrid(noWords);
  EXPECT_NE(one.find("size = 1 \n"), std::string::npos);
  EXPECT_EQ(one.find("\"words\""), std::string::npos);
}

TEST(PhoneticsWriter, DemoRoundTripsThroughAFile) {
  const Transcription demo = readTranscription(test::sourceDir() / "data/demo/eu-falo-papa.TextGrid");
  const auto path = test::scratchDir("phon-writer") / "demo.TextGrid";
  writeTextGrid(demo, path);
  const Transcription back = readTranscription(path);
  ASSERT_EQ(back.phones.size(), demo.phones.size());
  for (size_t i = 0; i < demo.phones.size(); ++i) {
    EXPECT_EQ(back.phones[i].ipa, demo.phones[i].ipa);
    EXPECT_EQ(back.phones[i].start_s, demo.phones[i].start_s);  // %.17g is exact
  }
  EXPECT_EQ(back.words.size(), 3u);
  EXPECT_THROW(formatTextGrid(Transcription{}), InputError);
}

}  // namespace
}  // namespace fala::phonetics
