// Heads nobody on the project modelled (../shared/heads, see its
// PROVENANCE.md; never copied into the repository), rendered under the demo
// utterance through `fala render` and through the library. facecap.glb:
// "model by Face Cap" (bannaflak.com). Skipped, saying so, without ../shared.
#include <cstring>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fala/compose/face_view.h"
#include "fala/compose/talking_head.h"
#include "fala/motion/trajectory.h"
#include "fala/render/image_measures.h"
#include "fala/visemes/viseme.h"

#include "compose_test_util.h"
#include "ffmpeg_probe.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;

struct ForeignHead {
  const char* file;       ///< in ../shared/heads
  const char* landmarks;  ///< tests/fixtures/heads
};

class ThirdPartyHead : public ::testing::TestWithParam<ForeignHead> {
 protected:
  void SetUp() override {
    const auto shared = sharedDir();
    if (!shared || !fs::exists(*shared / "heads" / GetParam().file)) {
      GTEST_SKIP() << "../shared/heads/" << GetParam().file << " not present: third-party head test skipped";
    }
    // A copy, so the test never writes beside the shared original.
    dir_ = scratchDir("foreign-head");
    glb_ = dir_ / GetParam().file;
    fs::copy_file(*shared / "heads" / GetParam().file, glb_);
  }
  fs::path dir_, glb_;
};

TEST_P(ThirdPartyHead, RendersTheDemoThroughTheBinary) {
  const fs::path clip = dir_ / "clip.mkv";
  const RunResult r = runFala({"render", "--audio", (sourceDir() / "data/demo/eu-falo-papa.wav").string(),
                               "--phones", demoTextGrid().string(), "--head", glb_.string(), "--landmarks",
                               fixture(std::string("heads/") + GetParam().landmarks).string(), "--size",
                               "160x120", "-o", clip.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ProbedClip p = probeClip(clip, true);
  ASSERT_EQ(p.rgba.size(), 48u);
  // The face moves: frame 31 (the [a] of "papa", 1.02 s) differs from frame 0 (rest).
  EXPECT_GT(render::differingPixelCount(p.rgba[0], p.rgba[31]), 100u);
}

TEST_P(ThirdPartyHead, JawOpensLipsMoveAndFiducialsTrackUnderTheDemo) {
  compose::TalkingHead head(
      compose::loadHead(glb_.string(), fixture(std::string("heads/") + GetParam().landmarks)), {320, 240});
  const face::FaceRig& rig = head.rig();
  const double u = rig.unitsPerMm();
  const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
  const auto trajectory =
      motion::FiducialTrajectory::build(visemes::assignVisemes(demoTranscription(), model));

  // Fiducials follow the trajectory at every frame of the clip, to 1e-4 mm.
  face::HeadMesh out;
  double worst_mm = 0;
  for (int64_t k = 0; k < 48; ++k) {
    const visemes::Posture p = trajectory.at(static_cast<double>(k) / 30.0);
    rig.deform(p, out);
    for (int f = 0; f < face::kRigFiducialCount; ++f) {
      const auto fid = static_cast<face::RigFiducial>(f);
      const face::VertexRef v = rig.fiducialVertex(fid);
      const glm::dvec3 at(out.parts[v.part].positions[v.vertex]);
      worst_mm = std::max(worst_mm, glm::length(at - rig.fiducialTarget(fid, p)) / u);
    }
  }
  EXPECT_LE(worst_mm, 1e-4);

  // In the images: at [a] the jaw is down and the lips apart, so the mouth
  // region changes a lot against rest; the chin's projection moves down.
  const render::PixelRect mouth = compose::mouthRegion(head.camera(), 320, 240, head.head().landmarks);
  const render::Image rest = head.renderPosture(model.viseme("rest").target);
  const render::Image a = head.renderPosture(model.viseme("a").target);
  const render::Image rounded = head.renderPosture(model.viseme("u").target);
  auto changedInMouth = [&](const render::Image& x) {
    size_t n = 0;
    for (int y = mouth.y; y < mouth.y + mouth.height; ++y)
      for (int xx = mouth.x; xx < mouth.x + mouth.width; ++xx)
        n += std::memcmp(x.pixel(xx, y), rest.pixel(xx, y), 3) != 0;
    return static_cast<double>(n) / (mouth.width * mouth.height);
  };
  EXPECT_GT(changedInMouth(a), 0.2) << "[a] changes the mouth region";
  EXPECT_GT(changedInMouth(rounded), 0.1) << "[u] changes the mouth region";
  // Neither head has a neck: the chin is the lowest thing in the frame, so the
  // jaw opening shows as the silhouette's bottom edge moving down.
  const uint8_t* bg = head.renderer().renderer().lighting().background;
  const auto restBox = render::foregroundBounds(rest.rgba, rest.width, rest.height, bg);
  const auto openBox = render::foregroundBounds(a.rgba, a.width, a.height, bg);
  ASSERT_TRUE(restBox && openBox);
  EXPECT_GE(openBox->y + openBox->height, restBox->y + restBox->height + 2)
      << "the chin does not drop at [a]";
}

INSTANTIATE_TEST_SUITE_P(SharedHeads, ThirdPartyHead,
                         ::testing::Values(ForeignHead{"facecap.glb", "facecap.landmarks.json"},
                                           ForeignHead{"mediapipe-canonical-face.glb",
                                                       "mediapipe-canonical-face.landmarks.json"}),
                         [](const auto& param) {
                           return std::string(param.param.file).substr(0, 7) == "facecap"
                                      ? std::string("facecap")
                                      : std::string("mediapipe");
                         });

}  // namespace
}  // namespace fala::test
