// The README's exit codes (2 input error, 3 environment, 1 a check failed)
// for the inputs of issue 17 items 4, 6 and 7 that need no stimulus set; the
// ones that do are in tests/experiment (SessionCli.*, LiveSession.*: a
// read-only database and a live session give 3, a damaged one 2).
#include <filesystem>

#include <gtest/gtest.h>

#include "support/test_support.h"

namespace fala {
namespace {
namespace fs = std::filesystem;

struct Case {
  const char* what;
  std::vector<std::string> args;
  int exitCode;
  const char* message;  ///< expected in stderr
};

TEST(ExitCodes, Issue17InputsGiveTheDocumentedCodesAndNameTheirCause) {
  const fs::path dir = test::scratchDir("exit-codes");
  const std::string header = "subject,session,trial,stimulus,item,condition,snr_db,response,correct,rt_ms\n";
  const std::string rows = "S01,1,0,a.mkv,papa,A,-12,papa,1,700\nS01,1,1,b.mkv,pipi,A,-6,none,0,800\n";
  test::writeText(dir / "twice.csv", header + rows + rows);
  test::writeText(dir / "latin1.csv", header + "Jo\xE3o,1,0,a.mkv,papa,A,-12,papa,1,700\n");
  fs::create_directories(dir / "empty-set");
  const std::string set = (dir / "empty-set").string(), db = (dir / "study.db").string();
  const std::vector<Case> cases = {
      {"every row twice",
       {"analyze", (dir / "twice.csv").string(), "-o", (dir / "r").string()},
       2,
       "twice.csv:4: trial: subject S01 trial 0 appears twice (lines 2 and 4)"},
      {"a Latin-1 subject code",
       {"analyze", (dir / "latin1.csv").string(), "-o", (dir / "r").string()},
       2,
       "latin1.csv:2: subject: not valid UTF-8"},
      {"a prefix with a space",
       {"session", "simulate", set, "--prefix", "S 1", "--db", db},
       2,
       "--prefix: prefix 'S 1'"},
      {"a prefix too long",
       {"session", "simulate", set, "--prefix", std::string(31, 'x'), "--db", db},
       2,
       "--prefix: prefix"},
      {"a name as subject code",
       {"session", "run", set, "--subject", "Maria Silva", "--db", db},
       2,
       "--subject: subject code 'Maria Silva'"},
  };
  for (const Case& c : cases) {
    const auto r = test::runFala(c.args);
    EXPECT_EQ(r.exitCode, c.exitCode) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.what << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(db)) << "a failed start created the study database";
  EXPECT_FALSE(fs::exists(dir / "r" / "results.json"));
}

}  // namespace
}  // namespace fala
