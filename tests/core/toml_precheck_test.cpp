// checkTomlText: refuses what toml++ 3.3.0 cannot parse safely (headers
// without a key, non-ASCII characters where it tests for whitespace) and
// passes valid TOML, also where lines start with brackets inside multi-line
// arrays and strings, and IPA in strings, keys and comments.
#include "fala/core/toml_precheck.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"

#include "support/test_support.h"

namespace fala {
namespace {

int errorLine(const std::string& text) {
  try {
    checkTomlText(text, "t.toml");
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "t.toml");
    return e.where().line;
  }
  return 0;
}

TEST(TomlPrecheck, HeadersWithoutKeyAreInputErrorsAtTheirLine) {
  EXPECT_EQ(errorLine("[[[1]]]\n"), 1);  // the cases of the toml++ fix (PR #301)
  EXPECT_EQ(errorLine("a = 1\n[[[a]]\n"), 2);
  EXPECT_EQ(errorLine("\n\n[[[]]\n"), 3);
  EXPECT_EQ(errorLine("[[=\n"), 1);
  EXPECT_EQ(errorLine("x = \"\"\"\n[a]\n\"\"\"\n[ (b)]\n"), 4);  // lines counted through a multi-line string
  EXPECT_EQ(errorLine("[[ [a]]\n"), 1);
  EXPECT_EQ(errorLine("  [#]\n"), 1);
  EXPECT_EQ(errorLine("[\n"), 1);
}

TEST(TomlPrecheck, ClosingBraceWhereAnArrayExpectsAValueIsAnInputError) {
  EXPECT_EQ(errorLine("a = [}\n"), 1);
  EXPECT_EQ(errorLine("a = [1,\n# c\n}\n"), 3);
  EXPECT_EQ(errorLine("snrs_db = [0, [[[[}.mkv\"\n"), 1);  // the fuzzer's case
}

TEST(TomlPrecheck, NonAsciiWhereWhitespaceIsTestedIsAnInputErrorAtItsLine) {
  // The fuzzer's case: a closed string followed by IPA (U+02C8).
  EXPECT_EQ(errorLine("a = 1\nnaming = \"{item} \"\u02C8\u028Ea\"\n"), 2);
  EXPECT_EQ(errorLine("x = 1\u00e9\n"), 1);
  EXPECT_EQ(errorLine("\u02C8a = 1\n"), 1);
  EXPECT_EQ(errorLine("[a \u00e9]\n"), 1);
  EXPECT_EQ(errorLine("s = \"\"\"\nab \\\n   \u028E\"\"\"\n"), 3);  // after a line-ending backslash
  EXPECT_EQ(errorLine("s = \"\"\"\nab \\\u02C8\"\"\"\n"),
            2);  // no escape (the fuzzer's fifth case)
                 // A bare value that runs into a string holding IPA (the fuzzer's second case: "id =
                 // 0\"papa\u0250\"").
  EXPECT_EQ(errorLine("\nid = 0\"papa\u0250\"\n"), 2);
  EXPECT_EQ(errorLine("m = [1, 2[\"\u0250\"]]\n"), 1);
  EXPECT_EQ(errorLine("t = {a = true\"\u0250\"}\n"), 1);
  EXPECT_EQ(errorLine("d = 1979-05-27 07:32\"\u0250\"\n"), 1);
}

TEST(TomlPrecheck, ValidTomlPasses) {
  const char* valid[] = {
      "[a]\nb = 1\n[[c]]\n[ d . e ]\n[\"q\".'r']\n[-_9]\n",
      "m = [\n  [1, 2],\n  [ [3], [4] ],\n  [[5]],\n  [[[6]]],\n  {x = 1},\n]\n[t]\n",
      "s = \"\"\"\n[[[not a header\n\"\"\"\nl = '''\n[=\n'''\n",
      "e = \"\\\"[[[\" # [[[\n# [[[ comment\nq = \"\"\"a\"\"\"\"\n",
      "k = 'x' \n  [indented]\n",
      "[a] # comment [[[\n",
      "[]\n",      // toml++ reports it (blank key): not this check's business
      "[ [a]]\n",  // toml++ reports it (brackets not contiguous)
      "t = \"\u02C8pap\u0250\" # \u028E\n[\"\u028Ea\"]\nm = [\"\u02C8a\", '\u028E']\n",
      "s = \"\"\"\nab \\\n   x\u028E\\n\u028E\"\"\"\n",
      "m = [\n  1,\n  \"\u0250\", # \u0250\n  {a = 1, b = \"\u0250\"},\n  1979-05-27 07:32:00, "
      "\"\u0250\"\n]\n",
      "d = 1979-05-27 07:32:00 # \u0250\nx = -inf\ny = [true,\"\u0250\"]\n",
      "e = []\nf = [ ]\ng = [1, 2,]\nh = [[], [1,], {}]\ni = {}\n",
  };
  for (const char* text : valid) EXPECT_EQ(errorLine(text), 0) << text;
}

// Every shipped protocol and model, and the protocol fixtures but the two regression ones (toml_*.toml).
TEST(TomlPrecheck, ShippedTomlFilesPass) {
  const auto root = std::filesystem::path(FALA_SOURCE_DIR);
  size_t files = 0;
  for (const auto& dir :
       {root / "protocols", root / "data" / "visemes", root / "tests" / "fixtures" / "protocols"})
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().extension() == ".toml" && entry.path().filename().string().rfind("toml_", 0) != 0) {
        EXPECT_NO_THROW(checkTomlText(readFile(entry.path()), entry.path().string())) << entry.path();
        ++files;
      }
  EXPECT_GE(files, 5u);
}

}  // namespace
}  // namespace fala
