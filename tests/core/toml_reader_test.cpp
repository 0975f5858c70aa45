// The one strict TOML reader (core/toml_reader.h) of protocols, viseme models
// and the articulation limits: one location format (file:line:col: key),
// unknown keys rejected the same way with "did you mean" suggestions, the
// pre-check run before toml++.
#include "fala/core/toml_reader.h"

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "fala/core/error.h"

namespace fala {
namespace {

InputError errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError({}, "none");
}

TEST(TomlReader, UnknownKeySuggestsTheCloseOneAtLineAndColumn) {
  const toml::table doc = parseToml("[speed]\nP1 = 150\n  aperure = 140\n", "l.toml");
  TomlTableReader root(doc, "l.toml", "");
  TomlTableReader speed(root.requiredTable("speed"), "l.toml", "speed");
  speed.requiredNumber("P1", 1, 5000);
  speed.optionalNumber("aperture", 100, 1, 5000);
  const InputError e = errorOf([&] { speed.rejectUnknownKeys(); });
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().column, 3);
  EXPECT_EQ(e.where().key, "speed.aperure");
  EXPECT_STREQ(e.what(), "l.toml:3:3: speed.aperure: unknown key \"aperure\" (did you mean \"aperture\"?)");
}

TEST(TomlReader, UnknownKeyFarFromAnyListsTheExpectedOnes) {
  const toml::table doc = parseToml("format = \"x\"\ncolour = 3\n", "m.toml");
  const InputError e = errorOf([&] { TomlReader("m.toml").onlyKeys(doc, "", {"format", "name"}); });
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(std::string(e.what()).find("unknown key \"colour\"; expected one of: format, name"),
            std::string::npos)
      << e.what();
}

TEST(TomlReader, TheFirstUnknownKeyInTheFileIsNamedNotTheFirstInAlphabet) {
  // toml++ iterates keys sorted; "zeta" comes first in the file.
  const toml::table doc = parseToml("zeta = 1\nname = \"n\"\nalpha = 2\n", "m.toml");
  const InputError e = errorOf([&] { TomlReader("m.toml").onlyKeys(doc, "", {"name"}); });
  EXPECT_EQ(e.where().key, "zeta");
  EXPECT_EQ(e.where().line, 1);
}

TEST(TomlReader, SyntaxErrorsAndPrecheckErrorsUseTheSameFormat) {
  const InputError syntax = errorOf([] { parseToml("a = 1\nb = \"open\n", "s.toml"); });
  EXPECT_EQ(syntax.where().line, 2);
  EXPECT_GT(syntax.where().column, 0);
  EXPECT_EQ(std::string(syntax.what())
                .rfind("s.toml:2:" + std::to_string(syntax.where().column) + ": not valid TOML: ", 0),
            0u)
      << syntax.what();
  // Found by the pre-check (toml++ 3.3.0 would assert): the column of the character after "[[".
  const InputError pre = errorOf([] { parseToml("a = 1\n[[=\n", "p.toml"); });
  EXPECT_STREQ(pre.what(), "p.toml:2:3: not valid TOML: a table header needs a key after '['");
  // Columns count code points, not bytes.
  const InputError ipa = errorOf([] { parseToml("k = \"ʃ\" ʒ\n", "u.toml"); });
  EXPECT_EQ(ipa.where().column, 9) << ipa.what();
}

TEST(TomlReader, TypedReadsNameWhatWasFound) {
  const toml::table doc = parseToml("n = \"3\"\nlist = [1, \"x\"]\nflag = 1\n", "t.toml");
  TomlTableReader t(doc, "t.toml", "");
  const InputError n = errorOf([&] { t.optionalNumber("n", 0, 0, 10); });
  EXPECT_STREQ(n.what(), "t.toml:1:5: n: expected a number, found a string");
  const InputError list = errorOf([&] { t.requiredNumberArray("list"); });
  EXPECT_EQ(list.where().key, "list[1]");
  EXPECT_NE(std::string(list.what()).find("expected a finite number, found a string"), std::string::npos);
  const InputError flag = errorOf([&] { TomlReader("t.toml").boolean(*doc.get("flag"), "flag"); });
  EXPECT_NE(std::string(flag.what()).find("expected true or false, found an integer"), std::string::npos);
  const InputError missing = errorOf([&] { t.requiredNumber("gain_db", -10, 10); });
  EXPECT_EQ(missing.where().line, 0);  // a key missing from the root belongs to the whole file
  EXPECT_NE(std::string(missing.what()).find("missing required key"), std::string::npos);
}

TEST(TomlReader, AMissingKeyNamesACloseUnreadOne) {
  const toml::table doc = parseToml("[noise]\nsnr_db = [0]\nramp = 0.5\n", "n.toml");
  TomlTableReader noise(*doc.get("noise")->as_table(), "n.toml", "noise");
  noise.requiredNumberArray("snr_db");
  const InputError e = errorOf([&] { noise.requiredNumber("ramp_s", 0, 1); });
  EXPECT_EQ(e.where().key, "noise.ramp_s");
  EXPECT_EQ(e.where().line, 1);  // the table's
  EXPECT_NE(std::string(e.what()).find("; is \"ramp\" (line 3) a misspelling of it?"), std::string::npos)
      << e.what();
  // A key already read is not offered.
  TomlTableReader again(*doc.get("noise")->as_table(), "n.toml", "noise");
  again.requiredNumberArray("snr_db");
  again.optionalNumber("ramp", 0, 0, 1);
  EXPECT_EQ(std::string(errorOf([&] { again.requiredNumber("ramp_s", 0, 1); }).what()).find("misspelling"),
            std::string::npos);
}

TEST(TomlReader, RangeAndChoiceErrorsSayWhatWasExpected) {
  const toml::table doc = parseToml("gain = 20\nmode = \"audio\"\n", "r.toml");
  TomlTableReader t(doc, "r.toml", "");
  EXPECT_NE(std::string(errorOf([&] { t.requiredNumber("gain", -10, 10); }).what())
                .find("expected a number in [-10, 10], found 20"),
            std::string::npos);
  EXPECT_NE(std::string(errorOf([&] {
                          t.requiredChoice("mode", {"audio-only", "video"});
                        }).what())
                .find("did you mean \"audio-only\"?"),
            std::string::npos);
}

}  // namespace
}  // namespace fala
