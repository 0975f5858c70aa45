// ARKit-rigged heads (docs/arkit.md): the bounded least-squares solver, the
// shape names, morph targets through the glTF loader, the solve on a
// synthetic ARKit rig, and facecap (../shared/heads, skipped when absent).
#include "fala/face/arkit_rig.h"

#include <cmath>
#include <cstdint>
#include <filesystem>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fala/core/files.h"
#include "fala/face/blendshape_solver.h"
#include "fala/face/gltf_loader.h"
#include "fala/face/landmarks_io.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/visemes/viseme.h"

#include "gltf_builder.h"
#include "support/test_support.h"
#include "synthetic_head.h"

namespace fala::face {
namespace {

// A fixed-seed generator for test data (splitmix64), uniform in [lo, hi).
struct Rand {
  uint64_t s;
  double operator()(double lo, double hi) {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) / 9007199254740992.0;
  }
};

BoundedLsqProblem randomProblem(size_t rows, size_t cols, Rand& r) {
  BoundedLsqProblem p;
  p.rows = rows, p.cols = cols;
  p.a.resize(rows * cols);
  for (double& v : p.a) v = r(-1, 1);
  p.b.assign(rows, 0.0);
  return p;
}

// Objective gradient / 2 computed here, independently of the solver.
std::vector<double> gradient(const BoundedLsqProblem& p, const std::vector<double>& w) {
  std::vector<double> res(p.rows), g(p.cols);
  for (size_t r = 0; r < p.rows; ++r) {
    res[r] = -p.b[r];
    for (size_t j = 0; j < p.cols; ++j) res[r] += p.a[r * p.cols + j] * w[j];
  }
  for (size_t j = 0; j < p.cols; ++j) {
    double s = 0;
    for (size_t r = 0; r < p.rows; ++r) s += p.a[r * p.cols + j] * res[r];
    const double prior = p.prior.empty() ? 0.0 : p.prior[j];
    g[j] = s + p.smoothness * (w[j] - prior) + p.ridge * w[j];
  }
  return g;
}

TEST(BoundedLsq, RecoversInteriorWeightsExactly) {
  Rand r{7};
  for (int trial = 0; trial < 20; ++trial) {
    BoundedLsqProblem p = randomProblem(15, 10, r);
    std::vector<double> truth(10);
    for (double& w : truth) w = r(0.05, 0.95);
    for (size_t i = 0; i < 15; ++i)
      for (size_t j = 0; j < 10; ++j) p.b[i] += p.a[i * 10 + j] * truth[j];
    p.ridge = 0;
    const BoundedLsqResult s = solveBoundedLsq(p);
    for (size_t j = 0; j < 10; ++j) EXPECT_NEAR(s.w[j], truth[j], 1e-9) << "trial " << trial;
    EXPECT_LT(s.residualNorm, 1e-9);
  }
}

TEST(BoundedLsq, BoundedSolutionSatisfiesOptimalityConditions) {
  Rand r{11};
  for (int trial = 0; trial < 50; ++trial) {
    // Fewer rows than columns (as for 15 fiducial coordinates and 27 shapes),
    // targets from weights far outside [0, 1]: many bounds are active.
    BoundedLsqProblem p = randomProblem(15, 27, r);
    for (double& b : p.b) b = r(-4, 4);
    p.ridge = 1e-4;
    p.smoothness = trial % 2 ? 0.01 : 0.0;
    p.prior.resize(27);
    for (double& w : p.prior) w = r(0, 1);
    const BoundedLsqResult s = solveBoundedLsq(p);
    const std::vector<double> g = gradient(p, s.w);
    for (size_t j = 0; j < 27; ++j) {
      ASSERT_GE(s.w[j], 0.0);
      ASSERT_LE(s.w[j], 1.0);
      if (s.w[j] > 0 && s.w[j] < 1) {
        EXPECT_NEAR(g[j], 0.0, 1e-9) << "free weight " << j;
      } else if (s.w[j] == 0) {
        EXPECT_GE(g[j], -1e-9) << "weight " << j << " at 0: raising it would lower the objective";
      } else {
        EXPECT_LE(g[j], 1e-9) << "weight " << j << " at 1: lowering it would lower the objective";
      }
    }
  }
}

TEST(BoundedLsq, SmoothnessPullsTowardThePreviousFrame) {
  Rand r{3};
  BoundedLsqProblem p = randomProblem(15, 27, r);
  for (double& b : p.b) b = r(-1, 1);
  p.prior.assign(27, 0.5);
  p.smoothness = 1e6;
  const BoundedLsqResult s = solveBoundedLsq(p);
  for (double w : s.w) EXPECT_NEAR(w, 0.5, 1e-3);
}

TEST(ArkitNames, SpellingsMapToTheSameShape) {
  EXPECT_EQ(arkitShapeIndex("eyeBlink_L"), 0);
  EXPECT_EQ(arkitShapeIndex("EyeBlinkLeft"), 0);
  EXPECT_EQ(arkitShapeIndex("eyeBlinkLeft"), 0);
  EXPECT_EQ(arkitShapeIndex("jawOpen"), 17);
  EXPECT_EQ(arkitShapeIndex("mouthLeft"), 21);
  EXPECT_EQ(arkitShapeIndex("MouthRight"), 22);
  EXPECT_EQ(arkitShapeIndex("tongueOut"), 51);
  EXPECT_EQ(arkitShapeIndex("mouthOpen"), -1);
  for (int i = 0; i < kArkitShapeCount; ++i) EXPECT_EQ(arkitShapeIndex(liveLinkShapeName(i)), i);
  // Every CSV blendshape column names a distinct shape.
  std::vector<bool> seen(kArkitShapeCount, false);
  for (int c = 0; c < kArkitShapeCount; ++c) {
    const int i = arkitShapeIndex(liveLinkCsvColumns()[static_cast<size_t>(c)]);
    ASSERT_GE(i, 0) << liveLinkCsvColumns()[static_cast<size_t>(c)];
    EXPECT_FALSE(seen[static_cast<size_t>(i)]);
    seen[static_cast<size_t>(i)] = true;
  }
  EXPECT_EQ(liveLinkCsvColumns()[15], "JawRight");  // the CSV's own order
}

// The synthetic head with 52 ARKit morph targets on its skin: smooth random
// offset fields, mirror-symmetric about x = 0 (so P2' moves as P2 mirrored,
// as postures require).
test::SyntheticHead arkitSyntheticHead(uint64_t seed) {
  test::SyntheticHead h = test::makeSyntheticHead();
  MeshPart& skin = h.mesh.parts[0];
  Rand r{seed};
  for (int i = 0; i < kArkitShapeCount; ++i) {
    MorphTarget t;
    t.name = std::string(arkitShapeNames()[static_cast<size_t>(i)]);
    const double yc = r(-55, 15), sx = r(15, 40), sy = r(10, 30);
    const glm::dvec3 amp(r(-4, 4), r(-8, 8), r(-4, 4));
    for (const glm::vec3& p : skin.positions) {
      const double phi = std::exp(-(p.x * p.x / (sx * sx) + (p.y - yc) * (p.y - yc) / (sy * sy)));
      t.positionDeltas.emplace_back(amp.x * p.x / 25.0 * phi, amp.y * phi, amp.z * phi);
    }
    skin.morphTargets.push_back(std::move(t));
  }
  return h;
}

glm::dvec3 at(const HeadMesh& m, VertexRef v) {
  return glm::dvec3(m.parts[v.part].positions[v.vertex]);
}

TEST(ArkitRig, ReproducesReachableFiducialsOnASyntheticRig) {
  const test::SyntheticHead h = arkitSyntheticHead(5);
  ASSERT_TRUE(hasArkitShapes(h.mesh));
  ArkitRigOptions o;
  o.rig.lipContact = false;
  o.smoothness = 0;
  o.ridge = 1e-10;
  const ArkitRig rig(h.mesh, h.landmarks, o);
  EXPECT_GE(rig.solvedShapes().size(), 12u);
  Rand r{99};
  for (int trial = 0; trial < 10; ++trial) {
    ArkitWeights truth{};
    for (int i : rig.solvedShapes()) truth[static_cast<size_t>(i)] = r(0, 1) < 0.5 ? r(0, 0.6) : 0.0;
    HeadMesh moved;
    rig.apply(truth, visemes::Posture{}, moved);
    visemes::Posture p;
    const RigFiducial order[4] = {kP1, kP2, kP3, kP4};
    for (int k = 0; k < 4; ++k) {
      const VertexRef v = rig.faceRig().fiducialVertex(order[k]);
      p.p[static_cast<size_t>(k)] = at(moved, v) - at(h.mesh, v);  // mm, frame = head frame here
    }
    const ArkitSolve s = rig.solve(p);
    EXPECT_LT(s.max_mm, 1e-6) << "trial " << trial;
    // The mesh in the solved weights puts each fiducial vertex on its target.
    HeadMesh out;
    rig.apply(s.weights, p, out);
    for (int f = 0; f < kRigFiducialCount; ++f) {
      const auto fid = static_cast<RigFiducial>(f);
      EXPECT_LT(
          glm::length(at(out, rig.faceRig().fiducialVertex(fid)) - rig.faceRig().fiducialTarget(fid, p)),
          1e-4)
          << "fiducial " << f;
    }
    for (double w : s.weights) {
      EXPECT_GE(w, 0.0);
      EXPECT_LE(w, 1.0);
    }
  }
}

TEST(ArkitRig, UnreachableTargetsStayInBoundsAndReportTheirError) {
  const test::SyntheticHead h = arkitSyntheticHead(5);
  const ArkitRig rig(h.mesh, h.landmarks);
  visemes::Posture far;
  far.p[3] = {0, -400, 0};  // the chin 40 cm down: beyond any weights in [0, 1]
  const ArkitSolve s = rig.solve(far);
  EXPECT_GT(s.max_mm, 50.0);
  for (double w : s.weights) {
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, 1.0);
  }
}

TEST(ArkitRig, RefusesAHeadWithoutTheShapes) {
  const test::SyntheticHead h = test::makeSyntheticHead();
  EXPECT_FALSE(hasArkitShapes(h.mesh));
  try {
    ArkitRigOptions o;
    o.rig.sourceName = "plain.glb";
    ArkitRig rig(h.mesh, h.landmarks, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.glb"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("missing 52"), std::string::npos) << e.what();
  }
}

TEST(GltfMorphTargets, ReadWithNamesAndTheNodeTransform) {
  test::GltfBuilder b;
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<float> d0 = {0, 0, 1, 0, 0, 0, 0, 0, 0}, d1 = {1, 0, 0, 0, 2, 0, 0, 0, 0};
  const std::vector<uint16_t> idx = {0, 1, 2};
  nlohmann::json prim = {
      {"attributes", {{"POSITION", b.positions(pos)}}},
      {"indices", b.accessor(idx, 5123, "SCALAR", 3)},
      {"targets", nlohmann::json::array({{{"POSITION", b.accessor(d0, 5126, "VEC3", 3)}},
                                         {{"POSITION", b.accessor(d1, 5126, "VEC3", 3)}}})}};
  const int m = b.mesh("face", nlohmann::json::array({prim}));
  b.doc["meshes"][m]["extras"] = {{"targetNames", {"jawOpen", "mouthSmile_L"}}};
  b.scene({b.node({{"mesh", m}, {"scale", {2, 2, 2}}})});
  const auto dir = test::scratchDir("gltf_morph");
  b.writeGlb(dir / "morph.glb");
  const GltfHead head = loadGltf(dir / "morph.glb");
  ASSERT_EQ(head.mesh.parts.size(), 1u);
  const auto& t = head.mesh.parts[0].morphTargets;
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].name, "jawOpen");
  EXPECT_EQ(t[1].name, "mouthSmile_L");
  EXPECT_EQ(t[0].positionDeltas[0], glm::vec3(0, 0, 2));  // scaled by the node
  EXPECT_EQ(t[1].positionDeltas[1], glm::vec3(0, 4, 0));
  EXPECT_TRUE(t[0].normalDeltas.empty());
}

std::optional<std::filesystem::path> facecap() {
  const auto shared = test::sharedDir();
  if (!shared || !std::filesystem::exists(*shared / "heads" / "facecap.glb")) return std::nullopt;
  return *shared / "heads" / "facecap.glb";
}

TEST(Facecap, ReproducesTheDemoTrajectoriesWithinAMillimetre) {
  const auto file = facecap();
  if (!file) GTEST_SKIP() << "../shared/heads/facecap.glb absent";
  const LoadedHead head = loadHead(*file, test::fixture("heads/facecap.landmarks.json"));
  ASSERT_TRUE(findArkitShapes(head.mesh).complete());
  const auto t = phonetics::readTranscription(findDataFile("demo/eu-falo-papa.TextGrid"));
  for (const char* name : {"cdv", "civ"}) {
    const auto model = visemes::VisemeModel::builtin(name);
    motion::TrajectoryOptions to;
    to.restLipGap_mm = model.restLipGap_mm();
    const auto trajectory = motion::FiducialTrajectory::build(visemes::assignVisemes(t, model), to);
    ArkitRigOptions o;
    o.rig.restLipGap_mm = model.restLipGap_mm();
    const ArkitRig rig(head.mesh, head.landmarks, o);
    ArkitWeights previous{};
    double worst = 0, sum2 = 0, jawAtA = 0;
    int frames = 0;
    for (int k = 0; k / 30.0 <= t.end_s(); ++k, ++frames) {
      const ArkitSolve s = rig.solve(trajectory.at(k / 30.0), k ? &previous : nullptr);
      previous = s.weights;
      worst = std::max(worst, s.rms_mm);
      sum2 += s.rms_mm * s.rms_mm;
      jawAtA = std::max(jawAtA, s.weights[17]);
    }
    // Measured 2026-12-16: 0.76 (cdv) and 0.75 (civ) mm RMS over the clip,
    // worst frame 1.57 and 1.51 mm (facecap's shapes cannot lower the chin
    // without pulling it back as far as the paper's [a] does).
    EXPECT_LE(std::sqrt(sum2 / frames), 1.0) << name;
    EXPECT_LT(worst, 2.0) << name;
    EXPECT_GT(jawAtA, 0.2) << name << ": jawOpen drives the openings";
  }
}

}  // namespace
}  // namespace fala::face
