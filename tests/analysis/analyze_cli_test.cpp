// `fala analyze` through the binary: a complete report, and located errors.
#include <gtest/gtest.h>

#include <filesystem>

#include "fala/analysis/simulate.h"
#include "fala/analysis/trials.h"

#include "support/test_support.h"

namespace fala::analysis {
namespace {
namespace fs = std::filesystem;

TEST(AnalysisCli, WritesACompleteReport) {
  SimulationModel m;
  m.subjects = 5;
  m.items = 9;
  m.seed = 12;
  const fs::path dir = fala::test::scratchDir("analyze-cli");
  fala::test::writeText(dir / "trials.csv", trialsToCsv(simulateTrials(m)));
  const auto r = fala::test::runFala({"analyze", (dir / "trials.csv").string(), "-o",
                                      (dir / "report").string(), "--reference", "A", "--bootstrap", "50"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* f :
       {"results.json", "index.html", "fig14_percent_correct.png", "fig14_percent_correct.svg"})
    EXPECT_TRUE(fs::exists(dir / "report" / f)) << f;
  EXPECT_NE(r.out.find("reference A"), std::string::npos) << r.out;
}

TEST(AnalysisCli, BadRowNamesLineAndColumnAndWritesNothing) {
  const fs::path dir = fala::test::scratchDir("analyze-cli-bad");
  fala::test::writeText(dir / "trials.csv",
                        "subject,condition,snr_db,item,correct\nS1,A,-12,pipɪ,1\nS1,A,-12,papɐ,maybe\n");
  const auto r =
      fala::test::runFala({"analyze", (dir / "trials.csv").string(), "-o", (dir / "report").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("trials.csv:3: correct: expected 0 or 1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "report" / "results.json"));
}

TEST(AnalysisCli, MissingReferenceIsNamedAndTheRestIsReported) {
  SimulationModel m;
  m.subjects = 2;
  m.items = 3;
  const fs::path dir = fala::test::scratchDir("analyze-cli-ref");
  fala::test::writeText(dir / "trials.csv", trialsToCsv(simulateTrials(m)));
  const auto r =
      fala::test::runFala({"analyze", (dir / "trials.csv").string(), "-o", (dir / "report").string(),
                           "--reference", "audio", "--bootstrap", "20"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("reference condition \"audio\" (--reference) is not in the data"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("reference absent"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "report" / "results.json"));
  EXPECT_TRUE(fs::exists(dir / "report" / "fig14_percent_correct.png"));
}

TEST(AnalysisCli, EmptyCsvIsAnInputError) {
  const fs::path dir = fala::test::scratchDir("analyze-cli-empty");
  fala::test::writeText(dir / "trials.csv", "subject,condition,snr_db,item,correct\n");
  const auto r =
      fala::test::runFala({"analyze", (dir / "trials.csv").string(), "-o", (dir / "report").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("trials.csv: no trials"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "report" / "results.json"));
}

}  // namespace
}  // namespace fala::analysis
