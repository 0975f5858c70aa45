// Malformed inputs of every format: each gives an InputError naming the file,
// the line and the problem; none crashes or leaks a std exception.
#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/phonetics/transcription_io.h"

namespace fala::phonetics {
namespace {

struct Case {
  std::string name;  // file name (decides the format)
  std::string bytes;
  int line;          // expected line (0 = whole file)
  std::string says;  // expected fragment of the message
};

// A short-format TextGrid with one phone tier whose interval lines follow
// "header" (8 lines: File type, Object class, blank, xmin, xmax, <exists>,
// size, then tier header of 5 lines → the first interval starts on line 13).
std::string shortTg(const std::string& intervals, int count, const std::string& tierXmax = "1") {
  return "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n" + tierXmax +
         "\n<exists>\n1\n"
         "\"IntervalTier\"\n\"phones\"\n0\n" +
         tierXmax + "\n" + std::to_string(count) + "\n" + intervals;
}

void expectError(const Case& c) {
  try {
    parseTranscription(c.bytes, c.name);
    ADD_FAILURE() << c.name << ": no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where().file, c.name) << what;
    EXPECT_EQ(e.where().line, c.line) << what;
    EXPECT_NE(what.find(c.says), std::string::npos) << c.name << ": " << what;
    if (c.line > 0) {
      EXPECT_NE(what.find(c.name + ":" + std::to_string(c.line)), std::string::npos) << what;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << c.name << ": not an InputError: " << e.what();
  }
}

TEST(PhoneticsMalformed, TextGridIntervals) {
  const std::vector<Case> cases = {
      {"overlap.TextGrid", shortTg("0\n0.5\n\"a\"\n0.4\n1\n\"p\"\n", 2), 16, "overlaps"},
      {"unsorted.TextGrid", shortTg("0.5\n1\n\"a\"\n0\n0.5\n\"p\"\n", 2), 16, "not sorted"},
      {"xmin_gt_xmax.TextGrid", shortTg("0.5\n0.2\n\"a\"\n", 1), 13, "after it ends"},
      {"zero_length.TextGrid", shortTg("0\n0\n\"a\"\n0\n1\n\"p\"\n", 2), 13, "zero-length"},
      {"nan_time.TextGrid", shortTg("0\nnan\n\"a\"\n", 1), 14, "finite"},
      {"inf_time.TextGrid", shortTg("0\ninf\n\"a\"\n", 1), 14, "finite"},
      {"not_a_number.TextGrid", shortTg("0\nabc\n\"a\"\n", 1), 14, "expected a number"},
      {"unknown_phone.TextGrid", shortTg("0\n1\n\"tSS\"\n", 1), 13, "\"tS\""},
      {"truncated.TextGrid", shortTg("0\n0.5\n\"a\"\n", 2), 15, "truncated"},
      {"truncated_string.TextGrid", shortTg("0\n1\n\"a\n", 1), 15, "never ends"},
      {"size_too_small.TextGrid", shortTg("0\n0.5\n\"a\"\n0.5\n1\n\"p\"\n", 1), 16, "declared"},
      {"negative_count.TextGrid", shortTg("", -1), 12, "whole"},
      {"huge_count.TextGrid", shortTg("0\n1\n\"a\"\n", 1000000000), 12, "whole"},
  };
  for (const auto& c : cases) expectError(c);
}

TEST(PhoneticsMalformed, TextGridStructure) {
  const std::vector<Case> cases = {
      {"not_praat.TextGrid", "hello world\n", 1, "ooTextFile"},
      {"binary_praat.TextGrid", "\"ooBinaryFile\"\n", 1, "binary TextGrid"},
      {"pitch.TextGrid", "File type = \"ooTextFile\"\nObject class = \"Pitch 1\"\n", 2, "TextGrid"},
      {"no_tiers.TextGrid", "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n1\n<absent>\n", 5,
       "no tiers"},
      {"bad_class.TextGrid",
       "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n1\n<exists>\n1\n\"Foo\"\n", 7,
       "tier class"},
      {"header_only.TextGrid", "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n", 2, "truncated"},
  };
  for (const auto& c : cases) expectError(c);
}

TEST(PhoneticsMalformed, Encodings) {
  std::string utf16NoBom;
  for (char c : std::string("File type = \"ooTextFile\"\n")) utf16NoBom += std::string{c, '\0'};
  const std::vector<Case> cases = {
      {"empty.TextGrid", "", 0, "empty file"},
      {"blank.txt", " \n\n  \n", 0, "white space"},
      {"utf16_no_bom.TextGrid", utf16NoBom, 1, "looks like UTF-16 without a byte-order mark"},
      {"binary.TextGrid",
       std::string("\x7f"
                   "ELF\x02\x01\x01\0\0\0\0\0\xff\xfe\x01",
                   16),
       1, "binary"},
      {"latin1.txt", "a 100\n\xe3 100\n", 2, "invalid UTF-8"},
      {"odd_utf16.TextGrid", std::string("\xFF\xFE\x41", 3), 0, "odd number"},
  };
  for (const auto& c : cases) expectError(c);
}

TEST(PhoneticsMalformed, LabAndPhoneDurations) {
  const std::vector<Case> cases = {
      {"overlap.lab", "0 5000000 a\n4000000 9000000 p\n", 2, "overlaps"},
      {"negative.lab", "0 1000000 a\n2000000 1000000 p\n", 2, "after it ends"},
      {"zero.lab", "0 0 a\n", 1, "zero-length"},
      {"nan.lab", "0 0.1 a\nnan 0.2 p\n", 2, "finite"},
      {"one_field.lab", "0 0.1 a\n0.2\n", 2, "one field"},
      {"unknown.lab", "0 0.1 a\n0.1 0.2 Q!\n", 2, "unknown phone"},
      {"zero.txt", "a 100\np 0\n", 2, "positive"},
      {"negative.txt", "a 100\np -3\n", 2, "positive"},
      {"nan.txt", "a 100\np nan\n", 2, "finite"},
      {"three_fields.txt", "a 100 200\n", 1, "two fields"},
      {"unknown.txt", "# header\nsil 100\nxx 50\n", 3, "unknown phone"},
      {"comments_only.txt", "# nothing\n# here\n", 0, "no phones"},
      // fuzz.phone_durations: 100 ms after 9.99e17 ms vanished in the running sum's rounding.
      {"huge_duration.txt", "sil 999000000048107076\noI~ 100\n", 1, "exceeds 24 hours"},
  };
  for (const auto& c : cases) expectError(c);
}

// Issue 17, item 7: a TextGrid label of 5 million characters took 7–15 s (the
// "did you mean" compared it with every phone) and the message quoted all of
// it (5 MB of stderr). The message quotes an excerpt of at most 80 code points.
TEST(PhoneticsMalformed, HugeLabelGivesAShortMessage) {
  for (const std::string unit : {std::string("q"), std::string("ɐ"), std::string("p\"\"")}) {
    std::string label;
    label.reserve(5'000'000 * unit.size());
    for (int i = 0; i < 5'000'000; ++i) label += unit;
    const std::string name = "huge_label.TextGrid";
    try {
      parseTranscription(shortTg("0\n1\n\"" + label + "\"\n", 1), name);
      ADD_FAILURE() << "a 5-million-character label was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.where().line, 13) << what.substr(0, 300);
      EXPECT_LT(what.size(), 600u) << what.substr(0, 600);
      EXPECT_NE(what.find("…"), std::string::npos) << what.substr(0, 600);
      EXPECT_NE(what.find(name + ":13"), std::string::npos) << what.substr(0, 600);
    }
  }
}

TEST(PhoneticsMalformed, HugeTierNameGivesAShortMessage) {
  const std::string tier(5'000'000, 't');
  const std::string bytes =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n1\n<exists>\n1\n"
      "\"IntervalTier\"\n\"" +
      tier + "\"\n0\n1\n1\n0\n1\n\"qqq\"\n";
  try {
    parseTranscription(bytes, "huge_tier.TextGrid");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), 1000u) << std::string(e.what()).substr(0, 1000);
  }
}

}  // namespace
}  // namespace fala::phonetics
