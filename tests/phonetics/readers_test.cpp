// Readers of timed transcriptions: every supported format parses to known
// phones and times. Times are compared to 1e-12 s: the files hold the exact
// decimal values, so only binary rounding separates them.
#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/text.h"
#include "fala/phonetics/transcription_io.h"

#include "support/test_support.h"

namespace fala::phonetics {
namespace {

constexpr double kTol_s = 1e-12;

struct Expect {
  std::string ipa;
  double start_s, end_s;
};

void expectPhones(const Transcription& t, const std::vector<Expect>& expected) {
  ASSERT_EQ(t.phones.size(), expected.size()) << t.sourceFile;
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(t.phones[i].ipa, expected[i].ipa) << "phone " << i;
    EXPECT_NEAR(t.phones[i].start_s, expected[i].start_s, kTol_s) << "phone " << i;
    EXPECT_NEAR(t.phones[i].end_s, expected[i].end_s, kTol_s) << "phone " << i;
  }
}

Transcription read(const std::string& fixture, ReadOptions o = {}) {
  return readTranscription(test::fixture("transcriptions/" + fixture), o);
}

std::string fixtureBytes(const std::string& name) {
  return readFile(test::fixture("transcriptions/" + name));
}

// UTF-8 → UTF-16 with a BOM.
std::string toUtf16(const std::string& utf8, bool bigEndian) {
  std::string out = bigEndian ? std::string("\xFE\xFF") : std::string("\xFF\xFE");
  const std::u32string cps = text::decodeUtf8(utf8).value();
  for (char32_t cp : cps) {
    std::vector<char16_t> units;
    if (cp >= 0x10000) {
      units = {char16_t(0xD800 + ((cp - 0x10000) >> 10)), char16_t(0xDC00 + ((cp - 0x10000) & 0x3FF))};
    } else {
      units = {char16_t(cp)};
    }
    for (char16_t u : units) {
      const char hi = static_cast<char>(u >> 8), lo = static_cast<char>(u & 0xFF);
      out += bigEndian ? std::string{hi, lo} : std::string{lo, hi};
    }
  }
  return out;
}

const std::vector<Expect> kDemo = {{kPause, 0, 0.15}, {"e", 0.15, 0.27}, {"w", 0.27, 0.35},
                                   {"f", 0.35, 0.47}, {"a", 0.47, 0.63}, {"l", 0.63, 0.70},
                                   {"ʊ", 0.70, 0.80}, {"p", 0.80, 0.92}, {"a", 0.92, 1.12},
                                   {"p", 1.12, 1.24}, {"ɐ", 1.24, 1.45}, {kPause, 1.45, 1.60}};

TEST(PhoneticsReaders, BundledDemoUtterance) {
  const Transcription t = readTranscription(test::sourceDir() / "data/demo/eu-falo-papa.TextGrid");
  expectPhones(t, kDemo);
  ASSERT_EQ(t.words.size(), 3u);
  EXPECT_EQ(t.words[0].text, "eu");
  EXPECT_EQ(t.words[1].text, "falo");
  EXPECT_EQ(t.words[2].text, "papa");
  EXPECT_NEAR(t.words[2].start_s, 0.80, kTol_s);
  EXPECT_NEAR(t.words[2].end_s, 1.45, kTol_s);
}

TEST(PhoneticsReaders, LongFormatWithWordsTierStressAndEscapedQuotes) {
  const Transcription t = read("long_format_words.TextGrid");
  expectPhones(t, {{kPause, 0, 0.1},
                   {"f", 0.1, 0.2},
                   {"a", 0.2, 0.35},
                   {"l", 0.35, 0.4},
                   {"ʊ", 0.4, 0.5},
                   {kPause, 0.5, 0.6}});
  EXPECT_TRUE(t.phones[1].stressed);  // "f (X-SAMPA stress)
  EXPECT_TRUE(t.phones[2].stressed);  // 'a
  EXPECT_FALSE(t.phones[3].stressed);
  ASSERT_EQ(t.words.size(), 1u);  // empty intervals dropped
  EXPECT_EQ(t.words[0].text, "diz \"falo\"");
  EXPECT_GT(t.phones[2].sourceLine, t.phones[1].sourceLine);
}

TEST(PhoneticsReaders, ShortFormat) {
  expectPhones(read("short_format.TextGrid"),
               {{kPause, 0, 0.1}, {"p", 0.1, 0.2}, {"a", 0.2, 0.3}, {"ɐ̃", 0.3, 0.45}, {kPause, 0.45, 0.5}});
}

TEST(PhoneticsReaders, Utf16WithByteOrderMarkBothEndiannesses) {
  const std::string utf8 = fixtureBytes("short_format.TextGrid");
  for (bool be : {false, true}) {
    const Transcription t = parseTranscription(toUtf16(utf8, be), "utf16.TextGrid");
    expectPhones(t,
                 {{kPause, 0, 0.1}, {"p", 0.1, 0.2}, {"a", 0.2, 0.3}, {"ɐ̃", 0.3, 0.45}, {kPause, 0.45, 0.5}});
  }
}

TEST(PhoneticsReaders, Utf8ByteOrderMarkAndCrlf) {
  std::string crlf = "\xEF\xBB\xBF";
  for (char c : fixtureBytes("../../../data/demo/eu-falo-papa.TextGrid"))
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Transcription t = parseTranscription(crlf, "crlf.TextGrid");
  expectPhones(t, kDemo);
  EXPECT_EQ(t.words.size(), 3u);
}

TEST(PhoneticsReaders, PointTierIsReadButNotChosenAsPhones) {
  expectPhones(read("point_tier.TextGrid"), {{"s", 0, 0.1}, {"i", 0.1, 0.3}, {kPause, 0.3, 0.4}});
}

TEST(PhoneticsReaders, PointTierCannotBeThePhoneTier) {
  try {
    read("point_tier_named_phones.TextGrid");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point tier"), std::string::npos) << e.what();
  }
  ReadOptions o;
  o.phoneTier = "tones";
  EXPECT_THROW(read("point_tier.TextGrid", o), InputError);
}

TEST(PhoneticsReaders, TierSelectionByNameAndByDefault) {
  ReadOptions o;
  o.phoneTier = "MAU";
  o.wordTier = "ORT";
  const Transcription t = read("tiers_maus_named.TextGrid", o);
  expectPhones(t, {{"p", 0, 0.1}, {"a", 0.1, 0.3}, {kPause, 0.3, 0.4}});
  ASSERT_EQ(t.words.size(), 1u);
  EXPECT_EQ(t.words[0].text, "pá");
  // Two interval tiers and no default name: the reader cannot guess.
  EXPECT_THROW(read("tiers_maus_named.TextGrid"), InputError);
  o.phoneTier = "nope";
  EXPECT_THROW(read("tiers_maus_named.TextGrid", o), InputError);
  // The only interval tier is the phone tier, whatever its name.
  expectPhones(read("single_interval_tier.TextGrid"), {{"ʃ", 0, 0.2}, {"u", 0.2, 0.5}});
}

TEST(PhoneticsReaders, GapsBecomePausesAndPausesMerge) {
  // Tier [0, 0.7]: gap 0–0.1, m ɐ̃, sp+sil (merged) + gap 0.4–0.5, j̃, gap 0.6–0.7.
  expectPhones(read("gap_and_pauses.TextGrid"), {{kPause, 0, 0.1},
                                                 {"m", 0.1, 0.2},
                                                 {"ɐ̃", 0.2, 0.3},
                                                 {kPause, 0.3, 0.5},
                                                 {"j̃", 0.5, 0.6},
                                                 {kPause, 0.6, 0.7}});
}

TEST(PhoneticsReaders, LabIn100NanosecondUnits) {
  expectPhones(read("lab_100ns.lab"),
               {{kPause, 0, 0.15}, {"e", 0.15, 0.27}, {"w", 0.27, 0.35}, {"f", 0.35, 0.47}});
}

TEST(PhoneticsReaders, LabInSecondsDetected) {
  expectPhones(read("lab_seconds.lab"), {{kPause, 0, 0.15}, {"e", 0.15, 0.27}, {"w", 0.27, 0.35}});
  // Integer times all below 1000: seconds, not 100 ns units.
  expectPhones(read("lab_seconds_integers.lab"), {{kPause, 0, 1}, {"a", 1, 2}, {kPause, 2, 3}});
}

TEST(PhoneticsReaders, LabOfWordsOnlyIsAnErrorThatSaysSo) {
  try {
    read("mfa_words_only.lab");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("words-only"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, 1);
  }
}

TEST(PhoneticsReaders, PhoneDurationsCumulateStartTimes) {
  const Transcription t = read("phone_durations.txt");
  expectPhones(t, {{kPause, 0, 0.15},
                   {"e", 0.15, 0.27},
                   {"w", 0.27, 0.35},
                   {"f", 0.35, 0.47},
                   {"a", 0.47, 0.63},
                   {"l", 0.63, 0.70},
                   {"ʊ", 0.70, 0.80},
                   {"p", 0.80, 0.92},
                   {"a", 0.92, 1.12},
                   {"p", 1.12, 1.24},
                   {"ɐ", 1.24, 1.45},
                   {kPause, 1.45, 1.60}});
  EXPECT_TRUE(t.phones[4].stressed);
  EXPECT_EQ(t.phones[1].sourceLine, 3);
}

TEST(PhoneticsReaders, EspeakDiphthongsSplitAndModifiersAbsorbed) {
  ReadOptions o;
  o.scheme = AliasScheme::Espeak;
  // eI (200 ms) → e + j of 100 ms each; &U~ → ɐ̃ w̃; "@-" joins the tap before it.
  expectPhones(read("espeak_diphthongs.dur", o), {{kPause, 0, 0.1},
                                                  {"b", 0.1, 0.18},
                                                  {"e", 0.18, 0.28},
                                                  {"j", 0.28, 0.38},
                                                  {"ŋ", 0.38, 0.43},
                                                  {"t", 0.43, 0.49},
                                                  {"ɐ̃", 0.49, 0.565},
                                                  {"w̃", 0.565, 0.64},
                                                  {"ɾ", 0.64, 0.70},
                                                  {"t", 0.70, 0.76}});
}

TEST(PhoneticsReaders, FormatDetectionByExtensionThenContent) {
  EXPECT_EQ(detectFormat("a.TextGrid", ""), TranscriptionFormat::TextGrid);
  EXPECT_EQ(detectFormat("a.textgrid", ""), TranscriptionFormat::TextGrid);
  EXPECT_EQ(detectFormat("a.lab", ""), TranscriptionFormat::Lab);
  EXPECT_EQ(detectFormat("a.txt", "File type = \"ooTextFile\"\n"), TranscriptionFormat::TextGrid);
  EXPECT_EQ(detectFormat("a.txt", "0 100 a\n"), TranscriptionFormat::Lab);
  EXPECT_EQ(detectFormat("a.phn", "# c\na 100\n"), TranscriptionFormat::PhoneDurations);
  EXPECT_EQ(detectFormat("noext", "a 100\n"), TranscriptionFormat::PhoneDurations);
}

}  // namespace
}  // namespace fala::phonetics
