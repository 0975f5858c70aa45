// The demo's `fala visemes` and `fala trajectory` against committed reference
// outputs (tests/reference/demo/, testsuite style): a change of the viseme
// rules, the models or the trajectory timing shows here as a named cell.
// Regenerate after an intended change with FALA_REGENERATE_REFERENCES=1, then
// review the diff and commit it.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/reference.h"
#include "support/test_support.h"

namespace fala {
namespace {

const std::string kDemo = (test::sourceDir() / "data/demo/eu-falo-papa.TextGrid").string();

// Times in the tables are printed to the microsecond or finer, positions in mm
// to 1e-6 mm or finer: a difference above 2e-6 is a change, not rounding.
constexpr double kTolerance = 2e-6;

struct Case {
  std::vector<std::string> args;
  std::string reference;
  char separator;
};

TEST(ReferenceOutputs, TheDemoVisemesAndTrajectoriesMatchTheCommittedOnes) {
  const std::vector<Case> cases = {
      {{"visemes", kDemo}, "demo/visemes-cdv.tsv", '\t'},
      {{"visemes", kDemo, "--model", "civ", "--explain"}, "demo/visemes-civ-explain.tsv", '\t'},
      {{"trajectory", kDemo}, "demo/trajectory-cdv-30fps.csv", ','},
      {{"trajectory", kDemo, "--model", "civ", "--fps", "30000/1001"},
       "demo/trajectory-civ-29.97fps.csv",
       ','},
  };
  for (const Case& c : cases) {
    const auto r = test::runFala(c.args);
    ASSERT_EQ(r.exitCode, 0) << c.reference << ": " << r.err;
    EXPECT_TRUE(test::matchesReferenceTable(r.out, c.reference, c.separator, kTolerance));
  }
}

}  // namespace
}  // namespace fala
