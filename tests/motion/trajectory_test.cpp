// Properties of eq. 1 trajectories: exact targets, zero slope at targets, C1
// continuity, no overshoot, exact frame times, and the knot-placement rules.
#include "fala/motion/trajectory.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fala/core/error.h"

namespace fala::motion {
namespace {

using visemes::Posture;
using visemes::VisemeSegment;
using visemes::VisemeTrack;

Posture posture(double seed) {
  Posture p;
  for (int i = 0; i < 4; ++i) p.p[i] = glm::dvec3(seed * (i + 1), -2.0 * seed + i, 0.5 * seed - i);
  return p;
}

VisemeSegment seg(const std::string& phone, double start, double end, double instant, const Posture& target) {
  VisemeSegment s;
  s.phone = phone;
  s.viseme = phone == phonetics::kPause ? "rest" : phone;
  s.start_s = start;
  s.end_s = end;
  s.target_s = start + instant * (end - start);
  s.pointTarget_s.fill(s.target_s);
  s.target = target;
  return s;
}

// These are properties of the paper's timing (§IV, eq. 1 between the visemes'
// instants); physiological_timing_test.cpp has the default timing's.
TrajectoryOptions paperTiming() {
  TrajectoryOptions o;
  o.timing = Timing::Paper;
  return o;
}

// sil p a p ɐ sil, as in "papa" with a p closure before its acoustic onset.
VisemeTrack papa() {
  return {seg("sil", 0.00, 0.30, 0.5, Posture{}), seg("p", 0.30, 0.38, -0.3, posture(1)),
          seg("a", 0.38, 0.55, 0.5, posture(4)),  seg("p", 0.55, 0.63, -0.3, posture(1)),
          seg("ɐ", 0.63, 0.78, 0.5, posture(2)),  seg("sil", 0.78, 1.10, 0.5, Posture{})};
}

double maxAbsDiff(const Posture& a, const Posture& b) {
  double m = 0;
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(a.p[i][c] - b.p[i][c]));
  return m;
}

TEST(Trajectory, PassesExactlyThroughEveryTarget) {
  const VisemeTrack track = papa();
  const auto traj = FiducialTrajectory::build(track, paperTiming());
  for (const VisemeSegment& s : track) {
    if (s.phone == phonetics::kPause) continue;
    EXPECT_EQ(maxAbsDiff(traj.at(s.target_s), s.target), 0.0) << s.phone << " at " << s.target_s;
  }
}

TEST(Trajectory, ZeroDerivativeAtTargets) {
  const auto traj = FiducialTrajectory::build(papa(), paperTiming());
  for (const Knot& k : traj.knots()) {
    EXPECT_LT(maxAbsDiff(traj.velocity(k.t_s), Posture{}), 1e-9) << k.viseme;
    // Numerically too: the symmetric difference quotient is O(h·Δ/span²) for a
    // cubic with zero slope (~5e-5 mm/s here) plus rounding (~1e-6 mm/s).
    const double h = 1e-8;
    Posture num;
    const Posture a = traj.at(k.t_s + h), b = traj.at(k.t_s - h);
    for (int i = 0; i < 4; ++i) num.p[i] = (a.p[i] - b.p[i]) / (2 * h);
    EXPECT_LT(maxAbsDiff(num, Posture{}), 1e-3) << k.viseme;
  }
}

TEST(Trajectory, C1ContinuousEverywhere) {
  const auto traj = FiducialTrajectory::build(papa(), paperTiming());
  // Value and derivative continuity at every knot from both sides.
  const double h = 1e-7;
  for (const Knot& k : traj.knots()) {
    EXPECT_LT(maxAbsDiff(traj.at(k.t_s - h), traj.at(k.t_s + h)), 1e-5);
    EXPECT_LT(maxAbsDiff(traj.velocity(k.t_s - h), traj.velocity(k.t_s + h)), 1e-2);
  }
  // Analytic velocity matches the difference quotient between knots.
  for (double t = 0.21; t < 0.99; t += 0.0137) {
    const double e = 1e-6;
    Posture num;
    const Posture a = traj.at(t + e), b = traj.at(t - e);
    for (int i = 0; i < 4; ++i) num.p[i] = (a.p[i] - b.p[i]) / (2 * e);
    EXPECT_LT(maxAbsDiff(num, traj.velocity(t)), 1e-4 * (1 + maxAbsDiff(num, Posture{}))) << t;
  }
}

TEST(Trajectory, NoOvershootBetweenTwoTargets) {
  const auto traj = FiducialTrajectory::build(papa(), paperTiming());
  const auto& ks = traj.knots();
  for (size_t i = 0; i + 1 < ks.size(); ++i) {
    for (int step = 0; step <= 200; ++step) {
      const double t = ks[i].t_s + (ks[i + 1].t_s - ks[i].t_s) * step / 200.0;
      const Posture p = traj.at(t);
      for (int f = 0; f < 4; ++f)
        for (int c = 0; c < 3; ++c) {
          const double lo = std::min(ks[i].posture.p[f][c], ks[i + 1].posture.p[f][c]);
          const double hi = std::max(ks[i].posture.p[f][c], ks[i + 1].posture.p[f][c]);
          EXPECT_GE(p.p[f][c], lo - 1e-12);
          EXPECT_LE(p.p[f][c], hi + 1e-12);
        }
    }
  }
}

TEST(Trajectory, MatchesEquationOneInTheMiddleOfAnInterval) {
  // Two knots: at s = 0.25 the weight of R is 3/16 − 2/64 = 0.15625 (eq. 1).
  Posture L = posture(1), R = posture(3);
  const FiducialTrajectory traj({Knot{1.0, L, "L"}, Knot{2.0, R, "R"}});
  const Posture mid = traj.at(1.25);
  for (int f = 0; f < 4; ++f)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(mid.p[f][c], L.p[f][c] + (R.p[f][c] - L.p[f][c]) * 0.15625, 1e-12);
}

TEST(Trajectory, RestInLeadingAndTrailingSilence) {
  const TrajectoryOptions o = paperTiming();
  const auto traj = FiducialTrajectory::build(papa(), o);
  const double firstTarget = 0.30 - 0.3 * 0.08;
  for (double t = 0.0; t <= firstTarget - o.anticipation_s; t += 0.001)
    EXPECT_EQ(maxAbsDiff(traj.at(t), Posture{}), 0.0) << t;
  const double lastTarget = 0.63 + 0.5 * 0.15;
  for (double t = lastTarget + o.release_s; t <= 1.2; t += 0.001)
    EXPECT_EQ(maxAbsDiff(traj.at(t), Posture{}), 0.0) << t;
  // And not at rest in between (the [a] target is far from rest).
  EXPECT_GT(maxAbsDiff(traj.at(0.465), Posture{}), 1.0);
}

TEST(Trajectory, LongInnerPauseReturnsToRestShortOneIsBridged) {
  VisemeTrack withLong = {seg("a", 0.0, 0.2, 0.5, posture(4)), seg("sil", 0.2, 1.2, 0.5, Posture{}),
                          seg("a", 1.2, 1.4, 0.5, posture(4))};
  const auto t1 = FiducialTrajectory::build(withLong, paperTiming());
  EXPECT_EQ(maxAbsDiff(t1.at(0.7), Posture{}), 0.0);  // rest in the middle of a 1-s pause

  VisemeTrack withShort = {seg("a", 0.0, 0.2, 0.5, posture(4)), seg("sil", 0.2, 0.3, 0.5, Posture{}),
                           seg("a", 0.3, 0.5, 0.5, posture(4))};
  const auto t2 = FiducialTrajectory::build(withShort, paperTiming());
  EXPECT_EQ(maxAbsDiff(t2.at(0.25), posture(4)), 0.0);  // same target on both sides: held, never rest
}

TEST(Trajectory, TargetsOutOfOrderAreMovedInsideTheirSegment) {
  // A 20-ms vowel with its target at 90 % followed by a [p] whose closure
  // (instant −0.5 of 100 ms) would come before it.
  VisemeTrack t = {seg("a", 0.10, 0.12, 0.9, posture(4)), seg("p", 0.12, 0.22, -0.5, posture(1))};
  const auto traj = FiducialTrajectory::build(t, paperTiming());
  ASSERT_GE(traj.knots().size(), 2u);
  for (size_t i = 1; i < traj.knots().size(); ++i) EXPECT_GT(traj.knots()[i].t_s, traj.knots()[i - 1].t_s);
  const auto& moved =
      *std::find_if(traj.knots().begin(), traj.knots().end(), [](const Knot& k) { return k.viseme == "p"; });
  EXPECT_TRUE(moved.moved);
  EXPECT_LE(moved.t_s, 0.22);
  EXPECT_GT(moved.t_s, 0.118);
}

TEST(Trajectory, EmptyOrSilentTrackIsRest) {
  EXPECT_EQ(maxAbsDiff(FiducialTrajectory::build({}, paperTiming()).at(0.3), Posture{}), 0.0);
  EXPECT_EQ(maxAbsDiff(FiducialTrajectory::build({seg("sil", 0, 1, 0.5, Posture{})}, paperTiming()).at(0.3),
                       Posture{}),
            0.0);
}

TEST(FrameTimes, TenMinutesAt2997AreExactlyKOverFps) {
  const double fps = 30000.0 / 1001.0;
  const int64_t n = framesCovering(600.0, fps);
  EXPECT_EQ(n, 17983);  // ceil(600 × 29.97002997…) = ceil(17982.018)
  const FiducialTrajectory traj({Knot{0.0, Posture{}, "a"}, Knot{600.0, posture(1), "b"}});
  const auto frames = traj.sample(fps, n);
  double accumulated = 0;
  int64_t accumulatedDiffers = 0;
  for (int64_t k = 0; k < n; ++k) {
    const double exact = static_cast<double>(k) / fps;
    ASSERT_EQ(frameTime(k, fps), exact);
    ASSERT_EQ(maxAbsDiff(frames[static_cast<size_t>(k)], traj.at(exact)), 0.0) << k;
    if (accumulated != exact) ++accumulatedDiffers;
    accumulated += 1.0 / fps;
  }
  // Accumulating durations would drift: the exact formula is not a formality.
  EXPECT_GT(accumulatedDiffers, n / 2);
}

TEST(FrameTimes, VideoCoversTheAudioRoundedUp) {
  EXPECT_EQ(framesCovering(1.0, 30), 30);  // exactly on a boundary
  EXPECT_EQ(framesCovering(1.0001, 30), 31);
  EXPECT_EQ(framesCovering(0.1, 30), 3);  // 0.1 × 30 = 3.0000000000000004
  EXPECT_EQ(framesCovering(0.0, 30), 0);
  EXPECT_THROW(framesCovering(1.0, 0), Error);
}

}  // namespace
}  // namespace fala::motion
