// End-to-end: `fala visemes`, `fala trajectory` and `fala demo` through the binary.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "fala/core/files.h"

#include "support/test_support.h"

namespace fala {
namespace {
namespace fs = std::filesystem;

const std::string kDemo = (test::sourceDir() / "data/demo/eu-falo-papa.TextGrid").string();

std::vector<std::vector<std::string>> table(const std::string& text, char sep) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, sep)) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(VisemesCommand, PrintsTheDocumentedTsv) {
  const auto r = test::runFala({"visemes", kDemo});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto rows = table(r.out, '\t');
  ASSERT_GE(rows.size(), 13u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"start_s", "end_s", "phone", "viseme", "target_s"}));
  // "Eu falo papa": sil e w f a l ʊ p a p ɐ sil; the logatome's first [p]
  // before stressed [a] is p1 ([pa], Table I); the medial one in [apɐ] too.
  std::vector<std::string> phones, visemes;
  for (size_t i = 1; i < rows.size(); ++i) {
    phones.push_back(rows[i][2]);
    visemes.push_back(rows[i][3]);
  }
  EXPECT_EQ(phones,
            (std::vector<std::string>{"sil", "e", "w", "f", "a", "l", "ʊ", "p", "a", "p", "ɐ", "sil"}));
  EXPECT_EQ(visemes[0], "rest");
  EXPECT_EQ(visemes[7], "p1");
  EXPECT_EQ(visemes[9], "p1");
  EXPECT_EQ(visemes[8], "a");
  // target_s = start + instant × duration lies near its segment.
  for (size_t i = 1; i < rows.size(); ++i) {
    const double s = std::stod(rows[i][0]), e = std::stod(rows[i][1]), t = std::stod(rows[i][4]);
    EXPECT_LT(s, e);
    EXPECT_GE(t, s - (e - s));
    EXPECT_LE(t, e);
  }
}

TEST(VisemesCommand, ContextIndependentModelDiffers) {
  const auto cdv = test::runFala({"visemes", kDemo, "--model", "cdv"});
  const auto civ = test::runFala({"visemes", kDemo, "--model", "civ"});
  ASSERT_EQ(civ.exitCode, 0) << civ.err;
  EXPECT_NE(cdv.out, civ.out);
  EXPECT_EQ(test::runFala({"visemes", kDemo, "--model", "nope"}).exitCode, 2);
}

TEST(TrajectoryCommand, WritesOneRowPerFrameAtKOverFps) {
  const fs::path out = test::scratchDir("traj") / "traj.csv";
  const auto r = test::runFala({"trajectory", kDemo, "--fps", "30000/1001", "-o", out.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto rows = table(readFile(out), ',');
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].size(), 13u);
  EXPECT_EQ(rows[0][0], "t_s");
  EXPECT_EQ(rows[0][12], "P4z");
  const double fps = 30000.0 / 1001.0;
  const size_t frames = static_cast<size_t>(std::ceil(1.6 * fps));  // the demo lasts 1.6 s
  ASSERT_EQ(rows.size() - 1, frames);
  for (size_t k = 0; k < frames; ++k) EXPECT_NEAR(std::stod(rows[k + 1][0]), k / fps, 5e-7) << k;
  // Rest at the first frame, the jaw open (P4y < 0) somewhere in the utterance.
  double minP4y = 0;
  for (size_t k = 1; k < rows.size(); ++k) minP4y = std::min(minP4y, std::stod(rows[k][11]));
  for (size_t c = 1; c < 13; ++c) EXPECT_EQ(std::stod(rows[1][c]), 0.0);
  EXPECT_LT(minP4y, -3.0);
}

TEST(EngineCommands, UnknownPhoneNamesFileLineAndSuggests) {
  const fs::path dir = test::scratchDir("badphone");
  test::writeText(dir / "bad.txt", "sil 100\np 80\nsh 90\na 120\n");
  const auto r = test::runFala({"visemes", (dir / "bad.txt").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("bad.txt:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sh"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;  // an error message, not a crash
}

TEST(EngineCommands, HelpDocumentsBothCommands) {
  const auto v = test::runFala({"visemes", "--help"});
  EXPECT_EQ(v.exitCode, 0);
  EXPECT_NE(v.out.find("target_s"), std::string::npos);
  const auto t = test::runFala({"trajectory", "--help"});
  EXPECT_NE(t.out.find("--fps"), std::string::npos);
  EXPECT_NE(t.out.find("P4"), std::string::npos);
}

TEST(TrajectoryCommand, BadFpsIsAnInputError) {
  const auto r = test::runFala({"trajectory", kDemo, "--fps", "0"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--fps"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fala
