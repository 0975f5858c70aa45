// End-to-end: `fala articulation` and `fala trajectory --timing` through the binary.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fala/core/files.h"

#include "support/test_support.h"

namespace fala {
namespace {
namespace fs = std::filesystem;

const std::string kDemo = (test::sourceDir() / "data/demo/eu-falo-papa.TextGrid").string();

// `--timing paper` reproduces, byte for byte, the 30-fps table `fala trajectory`
// wrote for the demo before the physiological timing existed (every fixture
// and both models: the motion test PaperTiming.ReproducesTheTrajectoriesOfBefore).
TEST(PaperTiming, ReproducesTheDemoTableThroughTheBinary) {
  const auto r = test::runFala({"trajectory", kDemo, "--timing", "paper"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, readFile(test::fixture("articulation/paper_reference/eu-falo-papa-cdv-30fps.csv")));
}

TEST(PaperTiming, TheDefaultTimingDiffersFromIt) {
  const auto paper = test::runFala({"trajectory", kDemo, "--timing", "paper"});
  const auto physiological = test::runFala({"trajectory", kDemo});
  ASSERT_EQ(physiological.exitCode, 0) << physiological.err;
  EXPECT_NE(paper.out, physiological.out);
}

TEST(ArticulationCommand, WritesTheReportWithHeldClosures) {
  const fs::path dir = test::scratchDir("articulation-demo");
  const auto r = test::runFala({"articulation", kDemo, "-o", dir.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* f : {"articulation.json", "articulation.png", "articulation.svg"})
    EXPECT_GT(fs::file_size(dir / f), 1000u) << f;
  const auto j = nlohmann::json::parse(readFile(dir / "articulation.json"));
  EXPECT_EQ(j["timing"], "physiological");
  EXPECT_EQ(j["model"], "cdv");
  ASSERT_EQ(j["points"].size(), 4u);
  EXPECT_LE(j["points"][2]["peak_speed_mm_s"].get<double>(), 400.0);
  int bilabials = 0;
  for (const auto& c : j["contacts"]) {
    if (c["kind"] != "bilabial") continue;
    ++bilabials;
    EXPECT_GE(c["share_in_contact"].get<double>(), 0.8);
    EXPECT_NEAR(c["contact_onset_offset_s"].get<double>(), 0.0, 0.020);
    EXPECT_NEAR(c["release_offset_s"].get<double>(), 0.0, 0.020);
    EXPECT_GE(c["closed_frames"].get<int>(), 2);
  }
  EXPECT_EQ(bilabials, 2);  // the two [p] of "papa"
  EXPECT_LE(j["max_frame_aperture_change_mm"].get<double>(), 5.0);
  ASSERT_TRUE(j["mesh"].is_object());
  EXPECT_EQ(j["mesh"]["interpenetrating_frames"], 0);
  EXPECT_LE(j["mesh"]["max_lip_overlap_mm"].get<double>(), 0.1);
}

TEST(ArticulationCommand, PaperTimingShowsTheUnheldClosures) {
  const fs::path dir = test::scratchDir("articulation-paper");
  const auto r =
      test::runFala({"articulation", kDemo, "--timing", "paper", "--head", "none", "-o", dir.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(readFile(dir / "articulation.json"));
  EXPECT_TRUE(j["mesh"].is_null());
  double worstShare = 1;
  for (const auto& c : j["contacts"])
    if (c["kind"] == "bilabial") worstShare = std::min(worstShare, c["share_in_contact"].get<double>());
  EXPECT_LT(worstShare, 0.8) << "the paper's timing does not hold the closure of \"papa\"";
}

TEST(ArticulationCommand, BadTimingIsAnInputErrorNamingTheOption) {
  const auto r =
      test::runFala({"articulation", kDemo, "--timing", "fast", "-o", test::scratchDir("bad").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--timing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("physiological"), std::string::npos) << r.err;
}

TEST(ArticulationCommand, HelpDocumentsIt) {
  const auto r = test::runFala({"articulation", "--help"});
  EXPECT_EQ(r.exitCode, 0);
  for (const char* word : {"--timing", "--model", "--head", "articulation.json", "contact"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
}

}  // namespace
}  // namespace fala
