// The rig of §V on a synthetic head: exact fiducials, jaw rotation, rigid and
// jaw parts, untouched far vertices, eq. 7–8 limits, zero posture = rest.
#include "fala/face/face_rig.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fala/core/error.h"

#include "face/synthetic_head.h"

namespace fala::face {
namespace {

using visemes::Posture;

Posture posture(glm::dvec3 p1, glm::dvec3 p2, glm::dvec3 p3, glm::dvec3 p4) {
  Posture p;
  p.p = {p1, p2, p3, p4};
  return p;
}

// Displacements in mm, head frame (x speaker's left, y up, z forward).
const Posture kOpenA = posture({0, 1.0, 0.5}, {-1.0, -4.0, -1.0}, {0, -9.0, -1.5}, {0, -12.0, -3.0});
const Posture kRoundU = posture({0, -1.0, 6.0}, {-8.0, -1.0, 3.0}, {0, 1.5, 5.0}, {0, -3.0, 0.5});
const Posture kLateral = posture({1.0, 0.5, -0.5}, {3.0, 2.0, -2.0}, {-1.5, -4.0, 1.0}, {2.0, -6.0, 1.5});
const Posture kSpread = posture({0, 0.5, -1.0}, {4.0, 1.0, -2.0}, {0, -2.0, -1.0}, {0, -2.0, -0.5});

glm::dvec3 pos(const HeadMesh& m, VertexRef v) {
  return glm::dvec3(m.parts[v.part].positions[v.vertex]);
}

TEST(FaceRig, FiducialVerticesTrackPosturesWithin1e4mm) {
  const auto head = fala::test::makeSyntheticHead();
  const FaceRig rig(head.mesh, head.landmarks);
  HeadMesh out;
  for (const Posture& p : {kOpenA, kRoundU, kLateral, kSpread}) {
    rig.deform(p, out);
    for (int f = 0; f < kRigFiducialCount; ++f) {
      const auto fid = static_cast<RigFiducial>(f);
      const double err_mm =
          glm::length(pos(out, rig.fiducialVertex(fid)) - rig.fiducialTarget(fid, p)) / rig.unitsPerMm();
      EXPECT_LT(err_mm, 1e-4) << "fiducial " << f;
    }
  }
  // Both corners: the right one mirrors P2's x displacement.
  rig.deform(kRoundU, out);
  const glm::dvec3 left = pos(out, rig.fiducialVertex(kP2)) - pos(head.mesh, rig.fiducialVertex(kP2));
  const glm::dvec3 right =
      pos(out, rig.fiducialVertex(kP2Mirror)) - pos(head.mesh, rig.fiducialVertex(kP2Mirror));
  EXPECT_NEAR(left.x, -8.0, 1e-4);
  EXPECT_NEAR(right.x, 8.0, 1e-4);
  EXPECT_NEAR(right.z, 3.0, 1e-4);
}

TEST(FaceRig, ZeroPostureGivesTheRestMeshExactly) {
  const auto head = fala::test::makeSyntheticHead();
  const FaceRig rig(head.mesh, head.landmarks);
  HeadMesh out;
  rig.deform(kOpenA, out);  // reuse of a deformed buffer must not leak into the next frame
  rig.deform(Posture{}, out);
  for (size_t p = 0; p < head.mesh.parts.size(); ++p) {
    EXPECT_EQ(out.parts[p].positions, head.mesh.parts[p].positions) << p;
    EXPECT_EQ(out.parts[p].normals, head.mesh.parts[p].normals) << p;
  }
}

TEST(FaceRig, JawOpeningRotatesTheChinDownAndBack) {
  const auto head = fala::test::makeSyntheticHead();
  const FaceRig rig(head.mesh, head.landmarks);
  // P4 straight down: the rotation about the TMJ (above and behind) takes the
  // chin down and, the farther below, the more backward.
  const Posture down = posture({}, {}, {}, {0, -10.0, 0});
  const TmjPose pose = rig.tmjPose(down);
  EXPECT_GT(pose.deltaTheta_rad, 0.02);  // θ4 grows toward π as the chin drops
  HeadMesh out;
  rig.deform(down, out);
  const VertexRef under{0, head.vertexAt(0, -70)};
  const glm::dvec3 d = pos(out, under) - pos(head.mesh, under);
  EXPECT_LT(d.y, -5.0);
  EXPECT_LT(d.z, -1.0);
  EXPECT_NEAR(rig.weights(under).jaw, 1.0, 0.0);
}

TEST(FaceRig, JawPartsMoveRigidlyRigidPartsNever) {
  const auto head = fala::test::makeSyntheticHead();
  const FaceRig rig(head.mesh, head.landmarks);
  HeadMesh out;
  rig.deform(kOpenA, out);
  const auto& restJaw = head.mesh.parts[1].positions;
  const auto& jaw = out.parts[1].positions;
  double moved = 0;
  for (size_t i = 0; i < jaw.size(); ++i) {
    moved = std::max(moved, double(glm::length(jaw[i] - restJaw[i])));
    for (size_t k = 0; k < jaw.size(); ++k)
      EXPECT_NEAR(glm::length(jaw[i] - jaw[k]), glm::length(restJaw[i] - restJaw[k]), 1e-4);
  }
  EXPECT_GT(moved, 3.0);  // mm
  EXPECT_EQ(out.parts[2].positions, head.mesh.parts[2].positions);
  // The lower teeth follow exactly the mandible transform that moves P4.
  const TmjPose pose = rig.tmjPose(kOpenA);
  EXPECT_GT(std::abs(pose.deltaTheta_rad), 0.01);
}

TEST(FaceRig, FarVerticesDoNotMove) {
  const auto head = fala::test::makeSyntheticHead();
  const FaceRig rig(head.mesh, head.landmarks);
  HeadMesh out;
  rig.deform(kOpenA, out);
  int checked = 0;
  const auto& rest = head.mesh.parts[0].positions;
  for (size_t v = 0; v < rest.size(); ++v) {
    const glm::dvec3 p(rest[v]);
    const bool outsideLips = rig.upperLip().s(p) >= std::pow(rig.upperLip().f, 2) &&
                             rig.lowerLip().s(p) >= std::pow(rig.lowerLip().f, 2);
    if (outsideLips && p.y > 10.0) {  // above the mandible plane's band here
      EXPECT_EQ(out.parts[0].positions[v], rest[v]) << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(FaceRig, LowerLipFollowsTheJawUpperLipDoesNot) {
  const auto head = fala::test::makeSyntheticHead();
  const FaceRig rig(head.mesh, head.landmarks);
  const VertexRef upperLip{0, head.vertexAt(10, 2)};
  const VertexRef lowerLipTop{0, head.lowerSlitCopy(10)};
  const VertexRef lowerLip{0, head.vertexAt(10, -4)};
  EXPECT_EQ(rig.weights(upperLip).jaw, 0.0);
  EXPECT_EQ(rig.weights(upperLip).region, 1);
  EXPECT_EQ(rig.weights(lowerLipTop).jaw, 1.0);  // above the mandible plane, yet lower lip
  EXPECT_EQ(rig.weights(lowerLipTop).region, 3);
  HeadMesh out;
  rig.deform(kOpenA, out);
  EXPECT_LT(pos(out, lowerLip).y - pos(head.mesh, lowerLip).y, -4.0);
  EXPECT_LT(pos(out, lowerLipTop).y - pos(head.mesh, lowerLipTop).y, -4.0);
  EXPECT_GT(pos(out, upperLip).y - pos(head.mesh, upperLip).y, -1.0);
  // The slit opens: lower copy well below the upper copy of the same vertex.
  EXPECT_GT(pos(out, upperLip).y - pos(out, lowerLipTop).y, 4.0);
}

TEST(FaceRig, NormalsAreRecomputedAfterDeformation) {
  const auto head = fala::test::makeSyntheticHead();
  const FaceRig rig(head.mesh, head.landmarks);
  HeadMesh out;
  rig.deform(kRoundU, out);
  double maxChange = 0;
  for (size_t v = 0; v < out.parts[0].normals.size(); ++v) {
    EXPECT_NEAR(glm::length(out.parts[0].normals[v]), 1.0f, 1e-5f);
    maxChange =
        std::max(maxChange, double(glm::length(out.parts[0].normals[v] - head.mesh.parts[0].normals[v])));
  }
  EXPECT_GT(maxChange, 0.05);
}

TEST(LipRegions, InterpolationAndFalloffLimits) {
  EXPECT_DOUBLE_EQ(lipInterpolationD(0.0, 7.0), 1.0);    // at the corner
  EXPECT_NEAR(lipInterpolationD(7.0, 0.0), 0.0, 1e-15);  // at P_i
  EXPECT_NEAR(lipInterpolationD(3.0, 3.0), 0.5, 1e-12);
  const double f = 1.6;
  EXPECT_DOUBLE_EQ(lipFalloffR(1.0, f), 1.0);  // inner spheroid: maximum influence
  EXPECT_NEAR(lipFalloffR(1.0 - 1e-9, f), lipFalloffR(1.0 + 1e-9, f), 1e-8);  // continuous there
  EXPECT_NEAR(lipFalloffR(0.0, f), 0.0, 1e-15);  // paper's inside branch: 0 at the centre
  EXPECT_EQ(lipFalloffR(f * f, f), 0.0);
  EXPECT_EQ(lipFalloffR(f * f + 0.5, f), 0.0);  // beyond the outer spheroid
  EXPECT_NEAR(lipFalloffR(f * f - 1e-9, f), 0.0, 1e-8);
  double last = 1.0;
  for (double s = 1.0; s < f * f; s += 0.01) {
    EXPECT_LE(lipFalloffR(s, f), last + 1e-15);
    last = lipFalloffR(s, f);
  }
}

TEST(FaceRig, BadLandmarksGiveInputErrors) {
  auto head = fala::test::makeSyntheticHead();
  Landmarks lm = head.landmarks;
  lm.f1 = lm.p1.position;  // inside the inner spheroid
  EXPECT_THROW(FaceRig(head.mesh, lm), InputError);
  lm = head.landmarks;
  lm.tmjCentre = {0, -200, 0};  // chin above the joint
  EXPECT_THROW(FaceRig(head.mesh, lm), InputError);
  lm = head.landmarks;
  lm.p1.part = 2;  // on a rigid part
  lm.p1.vertex = 0;
  EXPECT_THROW(FaceRig(head.mesh, lm), InputError);
}

}  // namespace
}  // namespace fala::face
