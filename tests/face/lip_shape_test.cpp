// Lip rounding with a shape (lip_shape.h): the profile function, and on the
// default head the opening at the cdv [u] target: a small orifice in the
// middle with the lateral lips closed, the fiducials still exact, and
// unrounded postures unchanged.
#include "fala/face/lip_shape.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fala/face/default_head.h"
#include "fala/face/face_rig.h"
#include "fala/visemes/viseme.h"

namespace fala::face {
namespace {

TEST(LipShape, RoundingIndexFromTheTargets) {
  const visemes::VisemeModel m = visemes::VisemeModel::builtin("cdv");
  EXPECT_NEAR(roundingIndex(m.viseme("u").target), 0.99, 0.01);  // corners 6 mm in, 4.45 mm forward
  EXPECT_DOUBLE_EQ(roundingIndex(m.viseme("i1").target), 0.0);
  EXPECT_DOUBLE_EQ(roundingIndex(m.viseme("a").target), 0.0);
  EXPECT_GT(roundingIndex(m.viseme("ʃ2").target), roundingIndex(m.viseme("s2").target));
}

TEST(LipShape, ProfileKeepsTheMiddleAndClosesTheSides) {
  // Full rounding, rest half-width 25 mm, corners 6 mm in, 4 mm aperture.
  EXPECT_NEAR(roundedGap_mm(0.0, 25.0, 6.0, 4.0, 4.0, 1.0), 4.0, 1e-12);
  EXPECT_NEAR(roundedGap_mm(10.0, 25.0, 6.0, 3.0, 4.0, 1.0), 0.0, 1e-12);  // 10 mm -> 7.6 mm now > 5
  EXPECT_LT(roundedGap_mm(4.0, 25.0, 6.0, 3.8, 4.0, 1.0), 3.8);
  EXPECT_DOUBLE_EQ(roundedGap_mm(10.0, 25.0, 6.0, 3.0, 4.0, 0.0), 3.0);  // no rounding: the lens
  EXPECT_LE(roundedGap_mm(1.0, 25.0, 0.0, 1.0, 4.0, 1.0), 1.0);          // never opens beyond the lens
}

struct Profile {
  double width_mm = 0;   // lateral extent (deformed) where the lips are > 0.3 mm apart
  double middle_mm = 0;  // gap at the middle
};

// The gap between the lowest upper-lip and the highest lower-lip edge vertex
// per 0.5-mm strip (rig frame, mm); the rest slit lies at y = 0 in the default head.
Profile profile(const FaceRig& rig, const HeadMesh& out) {
  const auto& rest = rig.rest().parts[0].positions;
  const auto& now = out.parts[0].positions;
  Profile p;
  double left = 1e9, right = -1e9;
  for (double x = -24.75; x < 25; x += 0.5) {
    double up = std::numeric_limits<double>::infinity(), low = -up, xNow = 0;
    for (size_t v = 0; v < rest.size(); ++v) {
      const VertexWeights w = rig.weights({0, static_cast<int>(v)});
      if (w.region == 0 || std::abs(rest[v].x - x) > 0.25 || std::abs(rest[v].y) > 1e-4) continue;
      if (w.region == 1) up = std::min(up, static_cast<double>(now[v].y)), xNow = now[v].x;
      if (w.region == 3) low = std::max(low, static_cast<double>(now[v].y));
    }
    if (!std::isfinite(up) || !std::isfinite(low)) continue;
    if (std::abs(x) < 0.3) p.middle_mm = up - low;
    if (up - low > 0.3) left = std::min(left, xNow), right = std::max(right, xNow);  // where the edge is now
  }
  p.width_mm = right >= left ? right - left : 0.0;
  return p;
}

TEST(LipShape, DefaultHeadUHasARoundOrifice) {
  const DefaultHead h = makeDefaultHead();
  const visemes::VisemeModel m = visemes::VisemeModel::builtin("cdv");
  const visemes::Posture u = m.viseme("u").target;
  RigOptions paperOptions, unevertedOptions;
  paperOptions.lipRounding = false;
  unevertedOptions.lipShape.evertGain = 0;  // the orifice's edges; eversion turns them out (below)
  const FaceRig rounded(h.mesh, h.landmarks, unevertedOptions), paper(h.mesh, h.landmarks, paperOptions);
  HeadMesh a, b;
  rounded.deform(u, a);
  paper.deform(u, b);
  const Profile pr = profile(rounded, a), pp = profile(paper, b);
  std::printf("[u] opening: paper %.1f mm wide, rounded %.1f mm wide; middle %.2f / %.2f mm\n", pp.width_mm,
              pr.width_mm, pp.middle_mm, pr.middle_mm);
  EXPECT_NEAR(pr.middle_mm, pp.middle_mm,
              0.1);  // the aperture: the profile's bins are centred 0.5 mm off the middle
  EXPECT_GE(pr.middle_mm / pr.width_mm, 0.3);
  EXPECT_LT(pr.width_mm, 0.5 * pp.width_mm);
  for (RigFiducial f : {kP1, kP2, kP2Mirror, kP3, kP4}) {
    const VertexRef v = rounded.fiducialVertex(f);
    const glm::dvec3 at(a.parts[static_cast<size_t>(v.part)].positions[static_cast<size_t>(v.vertex)]);
    EXPECT_LT(glm::length(at - rounded.fiducialTarget(f, u)), 1e-4) << "fiducial " << f;
  }
}

// The edges' gap per 0.5-mm strip between the corners (rig frame, mm):
// lowest upper-lip and highest lower-lip edge vertex.
std::vector<double> edgeGaps(const FaceRig& rig, const HeadMesh& out) {
  const auto& rest = rig.rest().parts[0].positions;
  const auto& now = out.parts[0].positions;
  std::vector<double> gaps;
  for (double x = -23.75; x < 24; x += 0.5) {
    double up = std::numeric_limits<double>::infinity(), low = -up;
    for (size_t v = 0; v < rest.size(); ++v) {
      const VertexWeights w = rig.weights({0, static_cast<int>(v)});
      if (w.region == 0 || std::abs(rest[v].x - x) > 0.25 || std::abs(rest[v].y) > 1e-4) continue;
      if (w.region == 1) up = std::min(up, static_cast<double>(now[v].y));
      if (w.region == 3) low = std::max(low, static_cast<double>(now[v].y));
    }
    if (std::isfinite(up) && std::isfinite(low)) gaps.push_back(up - low);
  }
  return gaps;
}

TEST(LipShape, ClosedLipsTouchAllAlongAndNeverCross) {
  const DefaultHead h = makeDefaultHead();
  const visemes::VisemeModel m = visemes::VisemeModel::builtin("cdv");
  RigOptions paperOptions;
  paperOptions.lipRounding = false;
  const FaceRig rig(h.mesh, h.landmarks), paper(h.mesh, h.landmarks, paperOptions);
  double paperSlit = 0;  // the widest opening the paper's lens leaves at a bilabial closure
  for (const visemes::Viseme& v : m.visemes()) {
    HeadMesh out, outPaper;
    rig.deform(v.target, out);
    paper.deform(v.target, outPaper);
    const std::vector<double> gaps = edgeGaps(rig, out);
    ASSERT_GT(gaps.size(), 35u);
    for (double g : gaps) EXPECT_GE(g, -1e-3) << v.name << ": the lower lip's edge passes above the upper's";
    if (v.contact == visemes::Viseme::Contact::Bilabial) {
      for (double g : gaps) EXPECT_LE(g, 0.1) << v.name << ": the closed lips leave a slit";
      for (double g : edgeGaps(paper, outPaper)) paperSlit = std::max(paperSlit, g);
    }
  }
  std::printf("bilabial closures: the paper's lens leaves the edges up to %.2f mm apart, shaped <= 0.1 mm\n",
              paperSlit);
}

TEST(LipShape, ProtrudedLipsEvertWhereTheyAreApart) {
  const DefaultHead h = makeDefaultHead();
  const visemes::VisemeModel m = visemes::VisemeModel::builtin("cdv");
  RigOptions plain;
  plain.lipShape.evertGain = 0;
  const FaceRig everted(h.mesh, h.landmarks), uneverted(h.mesh, h.landmarks, plain);
  const LipShapeOptions o;
  // The middle edge vertices' vertical turn-out (mm) and the largest change of
  // any inner-lip vertex (which stays), everted against not.
  struct Turn {
    double upper = 0, lower = 0, innerMoved = 0, anyMoved = 0;
  };
  auto turn = [&](const char* name) {
    HeadMesh a, b;
    everted.deform(m.viseme(name).target, a);
    uneverted.deform(m.viseme(name).target, b);
    const auto& rest = everted.rest().parts[0].positions;
    Turn t;
    for (size_t v = 0; v < rest.size(); ++v) {
      const VertexWeights w = everted.weights({0, static_cast<int>(v)});
      const glm::dvec3 d(a.parts[0].positions[v] - b.parts[0].positions[v]);
      t.anyMoved = std::max(t.anyMoved, glm::length(d));
      if (w.inner > 0) t.innerMoved = std::max(t.innerMoved, glm::length(d));
      if (w.region == 0 || std::abs(rest[v].x) > 0.3 || std::abs(rest[v].y) > 1e-4 || w.inner > 0) continue;
      (w.region == 1 ? t.upper : t.lower) = w.region == 1 ? d.y : -d.y;
    }
    return t;
  };
  const visemes::Posture& u = m.viseme("u").target;
  const Turn tu = turn("u");
  std::printf("[u] edges turned out: upper %.2f mm, lower %.2f mm\n", tu.upper, tu.lower);
  EXPECT_NEAR(tu.upper, lipEversion_mm(u.p[visemes::P1].z, o), 0.05);  // the middle is 1.5 mm+ apart
  EXPECT_GT(tu.lower, 0.3);
  EXPECT_LT(tu.innerMoved, 1e-6);                       // the inner lip stays: it shows as the orifice's rim
  EXPECT_GT(turn("ʃ2").upper, turn("s2").upper + 0.5);  // 5 mm against 3 mm of protrusion
  // Closed (the honest edges leave <= 0.1 mm, lip_shape.h): at most a trace.
  for (const char* closed : {"p1", "p2"}) EXPECT_LT(turn(closed).anyMoved, 0.02) << closed << " is closed";
  EXPECT_LT(turn("i1").anyMoved, 1e-6);  // spread, not protruded
}

TEST(LipShape, OpenUnroundedPosturesKeepTheirShape) {
  const DefaultHead h = makeDefaultHead();
  const visemes::VisemeModel m = visemes::VisemeModel::builtin("cdv");
  RigOptions paperOptions;
  paperOptions.lipRounding = false;
  const FaceRig rounded(h.mesh, h.landmarks), paper(h.mesh, h.landmarks, paperOptions);
  for (const char* name : {"a", "i1", "ɐ", "k2"}) {
    HeadMesh a, b;
    rounded.deform(m.viseme(name).target, a);
    paper.deform(m.viseme(name).target, b);
    double moved = 0;
    for (size_t p = 0; p < a.parts.size(); ++p)
      for (size_t v = 0; v < a.parts[p].positions.size(); ++v) {
        if (rounded.weights({static_cast<int>(p), static_cast<int>(v)}).inner > 0)
          continue;  // behind the lips
        moved = std::max(moved,
                         static_cast<double>(glm::length(a.parts[p].positions[v] - b.parts[p].positions[v])));
      }
    EXPECT_LT(moved, 0.5) << name << ": an open, unrounded mouth is the paper's lens within 0.5 mm";
    const Profile pa = profile(rounded, a), pb = profile(paper, b);
    EXPECT_NEAR(pa.middle_mm, pb.middle_mm, 0.35) << name;
  }
}

}  // namespace
}  // namespace fala::face
