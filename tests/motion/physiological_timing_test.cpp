// The physiological timing (docs/trajectories.md): contacts held through their
// acoustic interval, undershoot only where a speed limit binds, exact targets
// when time allows, C¹ curves, per-point instants.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/motion/articulation_report.h"
#include "fala/motion/trajectory.h"

namespace fala::motion {
namespace {

using visemes::Posture;
using visemes::VisemeSegment;
using visemes::VisemeTrack;
using Contact = visemes::Viseme::Contact;

Posture openVowel() {  // jaw and lips open as for [a], mm from rest
  Posture p;
  p.p[visemes::P1] = {0, 1.5, 0};
  p.p[visemes::P2] = {1.0, -3.0, 0};
  p.p[visemes::P3] = {0, -9.0, -1.0};
  p.p[visemes::P4] = {0, -10.0, -3.5};
  return p;
}

Posture closure() {  // [p]: P1 meets P3
  Posture p;
  p.p[visemes::P1] = {0, -1.0, 0.5};
  p.p[visemes::P3] = {0, -1.0, 0.2};
  p.p[visemes::P4] = {0, -3.0, -1.0};
  return p;
}

VisemeSegment seg(const std::string& phone, double start, double end, const Posture& target,
                  Contact contact = Contact::None, double instant = 0.5) {
  VisemeSegment s;
  s.phone = phone;
  s.viseme = phone;
  s.start_s = start;
  s.end_s = end;
  s.target_s = start + instant * (end - start);
  s.pointTarget_s.fill(s.target_s);
  s.contact = contact;
  s.target = target;
  return s;
}

// sil a p a sil with the given vowel and [p] durations.
VisemeTrack apa(double vowel_s, double stop_s) {
  const double t0 = 0.3;
  return {seg("sil", 0, t0, Posture{}), seg("a", t0, t0 + vowel_s, openVowel()),
          seg("p", t0 + vowel_s, t0 + vowel_s + stop_s, closure(), Contact::Bilabial),
          seg("a", t0 + vowel_s + stop_s, t0 + 2 * vowel_s + stop_s, openVowel()),
          seg("sil", t0 + 2 * vowel_s + stop_s, t0 + 2 * vowel_s + stop_s + 0.3, Posture{})};
}

double aperture(const Posture& p) {
  return p.p[visemes::P1].y - p.p[visemes::P3].y;
}

TEST(PhysiologicalTiming, HoldsABilabialClosureFromOnsetToRelease) {
  for (double vowel : {0.06, 0.10, 0.20}) {
    const VisemeTrack t = apa(vowel, 0.10);
    const auto tr = FiducialTrajectory::build(t);
    const VisemeSegment& p = t[2];
    // Contact (aperture ≤ 0) from within 20 ms of the onset to within 20 ms of the release.
    for (double x = p.start_s + 0.020; x <= p.end_s - 0.020; x += 0.001)
      EXPECT_LE(aperture(tr.at(x)), 1e-9) << "vowel " << vowel << " at " << x;
    EXPECT_GT(aperture(tr.at(p.start_s - 0.020)), 0.0) << vowel;
    EXPECT_GT(aperture(tr.at(p.end_s + 0.020)), 0.0) << vowel;
    const ArticulationFigures f = measureArticulation(tr, t);
    ASSERT_EQ(f.contacts.size(), 1u);
    ASSERT_TRUE(f.contacts[0].onsetOffset_s && f.contacts[0].releaseOffset_s);
    EXPECT_NEAR(*f.contacts[0].onsetOffset_s, 0.0, 0.005) << vowel;
    EXPECT_NEAR(*f.contacts[0].releaseOffset_s, 0.0, 0.005) << vowel;
    EXPECT_DOUBLE_EQ(f.contacts[0].shareInContact, 1.0) << vowel;
  }
}

TEST(PhysiologicalTiming, TheLipsAimBeyondContactByTheOverlap) {
  const VisemeTrack t = apa(0.2, 0.1);
  const auto tr = FiducialTrajectory::build(t);
  const double mid = 0.5 * (t[2].start_s + t[2].end_s);
  EXPECT_NEAR(aperture(tr.at(mid)), -ArticulationLimits::builtin().bilabialOverlap_mm, 1e-9);
}

TEST(PhysiologicalTiming, ReachesEveryTargetExactlyWhenTimeAllows) {
  const VisemeTrack t = apa(0.40, 0.15);  // slow speech: no limit binds
  const auto tr = FiducialTrajectory::build(t);
  for (int p = 0; p < visemes::kFiducialCount; ++p)
    for (const PointKnot& k : tr.pointKnots(p)) {
      EXPECT_EQ(glm::length(k.value - k.target), 0.0) << "P" << p + 1 << " " << k.viseme << " at " << k.t_s;
    }
}

TEST(PhysiologicalTiming, UndershootsOnlyWhereASpeedLimitBinds) {
  const ArticulationLimits& l = ArticulationLimits::builtin();
  const VisemeTrack t = apa(0.05, 0.07);  // 50-ms vowels: no mouth opens 10 mm and closes again in that time
  const auto tr = FiducialTrajectory::build(t);
  int undershot = 0;
  for (int p = 0; p < visemes::kFiducialCount; ++p) {
    const auto& ks = tr.pointKnots(p);
    for (size_t i = 0; i + 1 < ks.size(); ++i) {
      const double peak = 1.5 * glm::length(ks[i + 1].value - ks[i].value) / (ks[i + 1].t_s - ks[i].t_s);
      EXPECT_LE(peak, l.maxSpeed_mm_s[static_cast<size_t>(p)] * (1 + 1e-6) + 1e-6)
          << "P" << p + 1 << " " << i;
    }
    for (const PointKnot& k : ks) {
      if (k.fixed) {
        EXPECT_EQ(glm::length(k.value - k.target), 0.0) << "a contact or rest knot is always reached";
      }
      undershot += glm::length(k.value - k.target) > 0.01;
    }
  }
  EXPECT_GT(undershot, 0) << "the limits must bind in this track";
  // The aperture's own limit.
  const auto& up = tr.pointKnots(visemes::P1);
  const auto& lo = tr.pointKnots(visemes::P3);
  for (size_t i = 0; i + 1 < up.size(); ++i) {
    const double g = (up[i + 1].value.y - up[i].value.y) - (lo[i + 1].value.y - lo[i].value.y);
    EXPECT_LE(1.5 * std::abs(g) / (up[i + 1].t_s - up[i].t_s), l.maxApertureSpeed_mm_s * (1 + 1e-6) + 1e-6)
        << i;
  }
  // The undershot vowel still opens the mouth, less than asked.
  const double open = aperture(tr.at(t[1].target_s));
  EXPECT_GT(open, 0.5);
  EXPECT_LT(open, aperture(openVowel()));
}

TEST(PhysiologicalTiming, CurvesAreC1) {
  const VisemeTrack t = apa(0.07, 0.08);
  const auto tr = FiducialTrajectory::build(t);
  for (int p = 0; p < visemes::kFiducialCount; ++p)
    for (const PointKnot& k : tr.pointKnots(p)) {
      const Posture a = tr.at(k.t_s - 1e-7), b = tr.at(k.t_s + 1e-7);
      EXPECT_LT(glm::length(a.p[p] - b.p[p]), 1e-4) << "continuous at " << k.t_s;
      EXPECT_LT(glm::length(tr.velocity(k.t_s - 1e-7).p[p]), 0.05) << "zero slope at the knot " << k.t_s;
      EXPECT_LT(glm::length(tr.velocity(k.t_s + 1e-7).p[p]), 0.05) << "zero slope at the knot " << k.t_s;
    }
}

TEST(PhysiologicalTiming, EachPointAtItsOwnInstant) {
  VisemeTrack t = apa(0.3, 0.1);
  VisemeSegment& a = t[1];
  a.pointTarget_s = {a.start_s + 0.3 * 0.3, a.start_s + 0.5 * 0.3, a.start_s + 0.6 * 0.3,
                     a.start_s + 0.7 * 0.3};
  const auto tr = FiducialTrajectory::build(t);
  for (int p = 0; p < visemes::kFiducialCount; ++p) {
    bool found = false;
    for (const PointKnot& k : tr.pointKnots(p))
      found = found || (k.segment == 1 && k.t_s == a.pointTarget_s[static_cast<size_t>(p)]);
    EXPECT_TRUE(found) << "P" << p + 1;
    EXPECT_LT(glm::length(tr.velocity(a.pointTarget_s[static_cast<size_t>(p)]).p[p]), 1e-9) << "P" << p + 1;
  }
}

TEST(PhysiologicalTiming, HoldsALabiodentalConstrictionThroughTheFrication) {
  Posture f = closure();
  f.p[visemes::P3] = {0, 1.0, -3.4};  // lower lip up and back under the upper incisors
  VisemeTrack t = apa(0.12, 0.10);
  t[2] = seg("f", t[2].start_s, t[2].end_s, f, Contact::Labiodental);
  const auto tr = FiducialTrajectory::build(t);
  for (double x = t[2].start_s; x <= t[2].end_s; x += 0.001)
    EXPECT_LT(glm::length(tr.at(x).p[visemes::P3] - f.p[visemes::P3]), 1e-9) << x;
}

TEST(PhysiologicalTiming, TimingNamesParse) {
  EXPECT_EQ(parseTiming("paper", "--timing"), Timing::Paper);
  EXPECT_EQ(parseTiming("physiological", "--timing"), Timing::Physiological);
  EXPECT_THROW(parseTiming("fast", "--timing"), InputError);
  EXPECT_EQ(timingName(TrajectoryOptions{}.timing), "physiological");
}

}  // namespace
}  // namespace fala::motion
