// `fala animate` (docs/animate.md): every format written by the binary and
// parsed back here, checked against the library's own viseme track and ARKit
// solve. The ARKit formats use facecap (../shared/heads; skipped when absent).
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fala/face/arkit_rig.h"
#include "fala/face/landmarks_io.h"
#include "fala/motion/trajectory.h"
#include "fala/visemes/viseme.h"

#include "compose_test_util.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  return out;
}

// The merged viseme cues the library gives for the demo.
std::vector<std::pair<double, std::string>> expectedCues() {
  const auto track = visemes::assignVisemes(demoTranscription(), visemes::VisemeModel::builtin("cdv"));
  std::vector<std::pair<double, std::string>> out;
  for (const auto& s : track)
    if (out.empty() || out.back().second != s.viseme) out.emplace_back(s.start_s, s.viseme);
  return out;
}

TEST(Animate, RhubarbTsvListsTheVisemeTrack) {
  const fs::path out = scratchDir("animate_tsv") / "cues.tsv";
  const RunResult r =
      runFala({"animate", demoTextGrid().string(), "--format", "rhubarb-tsv", "-o", out.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::istringstream in(slurp(out));
  std::vector<std::pair<double, std::string>> cues;
  for (std::string line; std::getline(in, line);) {
    const auto f = split(line, '\t');
    ASSERT_EQ(f.size(), 2u) << line;
    cues.emplace_back(std::stod(f[0]), f[1]);
  }
  const auto expected = expectedCues();
  ASSERT_EQ(cues.size(), expected.size() + 1);  // + the closing cue at the end
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(cues[i].first, expected[i].first, 0.0005) << i;
    EXPECT_EQ(cues[i].second, expected[i].second) << i;
  }
  EXPECT_NEAR(cues.back().first, demoTranscription().end_s(), 0.0005);
}

TEST(Animate, RhubarbJsonCuesAreContiguousAndCoverTheUtterance) {
  const fs::path out = scratchDir("animate_rjson") / "cues.json";
  const RunResult r =
      runFala({"animate", demoTextGrid().string(), "--format", "rhubarb-json", "-o", out.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  const auto& cues = j.at("mouthCues");
  const auto expected = expectedCues();
  ASSERT_EQ(cues.size(), expected.size());
  EXPECT_DOUBLE_EQ(cues.front().at("start").get<double>(), 0.0);
  for (size_t i = 0; i < cues.size(); ++i) {
    EXPECT_EQ(cues[i].at("value").get<std::string>(), expected[i].second);
    EXPECT_LT(cues[i].at("start").get<double>(), cues[i].at("end").get<double>());
    if (i + 1 < cues.size()) {
      EXPECT_DOUBLE_EQ(cues[i].at("end").get<double>(), cues[i + 1].at("start").get<double>());
    }
  }
  EXPECT_NEAR(cues.back().at("end").get<double>(), j.at("metadata").at("duration").get<double>(), 1e-9);
}

TEST(Animate, ArkitFormatsNeedAHeadAndAKnownFormat) {
  RunResult r = runFala({"animate", demoTextGrid().string(), "--format", "arkit-csv"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--head"), std::string::npos) << r.err;
  r = runFala({"animate", demoTextGrid().string(), "--format", "bvh"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("arkit-csv"), std::string::npos) << r.err;
}

class AnimateFacecap : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto shared = sharedDir();
    if (!shared || !fs::exists(*shared / "heads/facecap.glb"))
      GTEST_SKIP() << "../shared/heads/facecap.glb absent";
    glb_ = *shared / "heads/facecap.glb";
    // The library's solve of the same frames, for comparison.
    const face::LoadedHead head = face::loadHead(glb_, fixture("heads/facecap.landmarks.json"));
    const face::ArkitRig rig(head.mesh, head.landmarks);
    const auto model = visemes::VisemeModel::builtin("cdv");
    motion::TrajectoryOptions to;
    to.restLipGap_mm = model.restLipGap_mm();
    const auto trajectory =
        motion::FiducialTrajectory::build(visemes::assignVisemes(demoTranscription(), model), to);
    face::ArkitWeights previous{};
    for (int64_t k = 0; k < motion::framesCovering(demoTranscription().end_s(), 30.0); ++k) {
      previous = rig.solve(trajectory.at(k / 30.0), k ? &previous : nullptr).weights;
      expected_.push_back(previous);
    }
  }
  RunResult run(const std::string& format, const fs::path& out) {
    return runFala({"animate", demoTextGrid().string(), "--format", format, "--head", glb_.string(),
                    "--landmarks", fixture("heads/facecap.landmarks.json").string(), "-o", out.string()});
  }
  fs::path glb_;
  std::vector<face::ArkitWeights> expected_;
};

TEST_F(AnimateFacecap, LiveLinkCsvParsesBackToTheSolvedWeights) {
  const fs::path out = scratchDir("animate_csv") / "take.csv";
  const RunResult r = run("arkit-csv", out);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::istringstream in(slurp(out));
  std::string line;
  std::getline(in, line);
  const auto header = split(line, ',');
  ASSERT_EQ(header.size(), 63u);
  EXPECT_EQ(header[0], "Timecode");
  EXPECT_EQ(header[1], "BlendShapeCount");
  EXPECT_EQ(header[2], "EyeBlinkLeft");
  EXPECT_EQ(header[62], "RightEyeRoll");
  size_t k = 0;
  double maxJaw = 0;
  for (; std::getline(in, line); ++k) {
    const auto f = split(line, ',');
    ASSERT_EQ(f.size(), 63u) << "row " << k;
    int hh, mm, ss, ff, ms;
    ASSERT_EQ(std::sscanf(f[0].c_str(), "%d:%d:%d:%d.%d", &hh, &mm, &ss, &ff, &ms), 5) << f[0];
    EXPECT_EQ((hh * 3600 + mm * 60 + ss) * 30 + ff, static_cast<int>(k));
    EXPECT_EQ(f[1], "61");
    ASSERT_LT(k, expected_.size());
    for (int c = 0; c < face::kArkitShapeCount; ++c) {
      const double v = std::stod(f[static_cast<size_t>(c + 2)]);
      const int shape = face::arkitShapeIndex(header[static_cast<size_t>(c + 2)]);
      EXPECT_NEAR(v, expected_[k][static_cast<size_t>(shape)], 1e-6) << header[c + 2] << " row " << k;
      if (header[c + 2] == "JawOpen") maxJaw = std::max(maxJaw, v);
    }
  }
  EXPECT_EQ(k, expected_.size());
  EXPECT_GT(maxJaw, 0.2);
}

TEST_F(AnimateFacecap, JsonCarriesWeightsAndTheFiducialErrorPerFrame) {
  const fs::path out = scratchDir("animate_json") / "take.json";
  const RunResult r = run("json", out);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(j.at("shapes").size(), 52u);
  EXPECT_EQ(j.at("shapes")[17], "jawOpen");
  const auto& frames = j.at("frames");
  ASSERT_EQ(frames.size(), expected_.size());
  double sum2 = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_NEAR(frames[k].at("t_s").get<double>(), k / 30.0, 1e-12);
    const auto& w = frames[k].at("weights");
    ASSERT_EQ(w.size(), 52u);
    for (size_t i = 0; i < 52; ++i) EXPECT_NEAR(w[i].get<double>(), expected_[k][i], 1e-6);
    const double e = frames[k].at("fiducial_error_mm").get<double>();
    EXPECT_LT(e, 2.0);
    sum2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum2 / frames.size()), j.at("fiducial_error_rms_mm").get<double>(), 1e-3);
  EXPECT_LE(j.at("fiducial_error_rms_mm").get<double>(), 1.0);
}

}  // namespace
}  // namespace fala::test
