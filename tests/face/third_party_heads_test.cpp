// The rig drives heads nobody on the project modelled (../shared/heads, see
// its PROVENANCE.md; not copied into the repository). The landmark sidecars
// are ours: tests/fixtures/heads/*.landmarks.json.
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fala/face/face_rig.h"
#include "fala/face/landmarks_io.h"

#include "support/test_support.h"

namespace fala::face {
namespace {

using visemes::Posture;

std::optional<std::filesystem::path> sharedHead(const std::string& name) {
  const auto shared = fala::test::sharedDir();
  if (!shared || !std::filesystem::exists(*shared / "heads" / name)) return std::nullopt;
  return *shared / "heads" / name;
}

Posture posture(glm::dvec3 p1, glm::dvec3 p2, glm::dvec3 p3, glm::dvec3 p4) {
  Posture p;
  p.p = {p1, p2, p3, p4};
  return p;
}

// An [a]-like opening and a [u]-like protrusion, mm (head frame).
const Posture kA = posture({0, 1.0, 0.5}, {-1.0, -4.0, -1.0}, {0, -10.0, -1.5}, {0, -12.0, -3.0});
const Posture kU = posture({0, -1.0, 6.0}, {-8.0, -1.0, 3.0}, {0, 1.5, 5.0}, {0, -3.0, 0.5});

void driveHead(const std::filesystem::path& glb, const std::string& sidecar, int lowerLipNeighbour) {
  const LoadedHead head = loadHead(glb, fala::test::fixture("heads/" + sidecar));
  const FaceRig rig(head.mesh, head.landmarks, RigOptions{3.0, sidecar});
  const double u = rig.unitsPerMm();
  HeadMesh out;
  auto moved_mm = [&](VertexRef v) {
    return (glm::dvec3(out.parts[v.part].positions[v.vertex]) -
            glm::dvec3(head.mesh.parts[v.part].positions[v.vertex])) /
           u;
  };
  for (const Posture* p : {&kA, &kU}) {
    rig.deform(*p, out);
    for (int f = 0; f < kRigFiducialCount; ++f) {
      const auto fid = static_cast<RigFiducial>(f);
      const VertexRef v = rig.fiducialVertex(fid);
      const double err_mm =
          glm::length(glm::dvec3(out.parts[v.part].positions[v.vertex]) - rig.fiducialTarget(fid, *p)) / u;
      EXPECT_LT(err_mm, 1e-4) << glb.filename() << " fiducial " << f;
    }
  }
  rig.deform(kA, out);
  const VertexRef p4 = rig.fiducialVertex(kP4);
  const VertexRef lip{rig.fiducialVertex(kP3).part, lowerLipNeighbour};
  EXPECT_LT(moved_mm(p4).y, -10.0);  // the jaw opens
  EXPECT_LT(moved_mm(lip).y, -4.0) << "a lower-lip vertex beside P3 moves down with the jaw";
  EXPECT_GT(rig.weights(lip).jaw, 0.99);
  rig.deform(kU, out);
  EXPECT_GT(moved_mm(rig.fiducialVertex(kP1)).z, 5.0);  // lips protrude
  EXPECT_GT(moved_mm(lip).z, 1.0);
}

TEST(ThirdPartyHeads, MediapipeCanonicalFace) {
  const auto glb = sharedHead("mediapipe-canonical-face.glb");
  if (!glb)
    GTEST_SKIP() << "../shared/heads/mediapipe-canonical-face.glb not present; third-party head test skipped";
  // MediaPipe 16 is on the lower lip's outer contour beside 17 (P3).
  driveHead(*glb, "mediapipe-canonical-face.landmarks.json", 16);
}

TEST(ThirdPartyHeads, FacecapWithBakedNodeTransforms) {
  const auto glb = sharedHead("facecap.glb");
  if (!glb) GTEST_SKIP() << "../shared/heads/facecap.glb not present; third-party head test skipped";
  const GltfHead gltf = loadGltf(*glb);
  // World-space positions from PROVENANCE.md: rotation and scale of the nodes baked.
  const auto& head = gltf.mesh.parts.at(2);
  ASSERT_EQ(head.name, "head");
  EXPECT_NEAR(head.positions[1480].x, -0.006f, 1e-3f);
  EXPECT_NEAR(head.positions[1480].y, -0.346f, 1e-3f);
  EXPECT_NEAR(head.positions[1480].z, 0.689f, 1e-3f);
  EXPECT_NEAR(head.positions[576].y, -0.735f, 1e-3f);
  driveHead(*glb, "facecap.landmarks.json", 955);
}

}  // namespace
}  // namespace fala::face
