#include "fala/motion/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fala/core/error.h"
#include "fala/motion/tongue.h"

#include "hermite.h"
#include "timing_internal.h"

namespace fala::motion {

namespace {

void checkIncreasing(const std::vector<PointKnot>& knots, int point) {
  for (size_t i = 1; i < knots.size(); ++i)
    if (!(knots[i].t_s > knots[i - 1].t_s))
      throw InternalError("P" + std::to_string(point + 1) + " knots not strictly increasing at " +
                          std::to_string(knots[i].t_s) + " s (" + knots[i].viseme + ")");
}

}  // namespace

std::string_view timingName(Timing timing) {
  return timing == Timing::Paper ? "paper" : "physiological";
}

Timing parseTiming(std::string_view name, const std::string& key) {
  if (name == "paper") return Timing::Paper;
  if (name == "physiological") return Timing::Physiological;
  throw InputError({"", 0, key}, "unknown timing '" + std::string(name) +
                                     "': expected physiological (held contacts, speed limits; the default) "
                                     "or paper (eq. 1 between the visemes' instants, as §IV)");
}

FiducialTrajectory::FiducialTrajectory(std::vector<Knot> knots) : knots_(std::move(knots)) {
  for (size_t i = 1; i < knots_.size(); ++i) {
    if (!(knots_[i].t_s > knots_[i - 1].t_s)) {
      throw InternalError("trajectory knots not strictly increasing at " + std::to_string(knots_[i].t_s) +
                          " s (" + knots_[i].viseme + ")");
    }
  }
  for (int p = 0; p < visemes::kFiducialCount; ++p) {
    auto& pts = points_[static_cast<size_t>(p)];
    for (const Knot& k : knots_)
      pts.push_back({k.t_s, k.posture.p[p], k.posture.p[p], k.viseme,
                     k.viseme == "rest" ? PointKnot::Role::Rest : PointKnot::Role::Target, false, k.moved,
                     0});
    for (const PointKnot& k : pts) times_[static_cast<size_t>(p)].push_back(k.t_s);
  }
}

FiducialTrajectory::FiducialTrajectory(std::array<std::vector<PointKnot>, visemes::kFiducialCount> points)
    : points_(std::move(points)), timing_(Timing::Physiological) {
  for (int p = 0; p < visemes::kFiducialCount; ++p) {
    checkIncreasing(points_[static_cast<size_t>(p)], p);
    for (const PointKnot& k : points_[static_cast<size_t>(p)])
      times_[static_cast<size_t>(p)].push_back(k.t_s);
  }
}

// Eq. 1 on one point's knots: the first knot's value before it, the last's after it.
FiducialTrajectory FiducialTrajectory::build(const visemes::VisemeTrack& track,
                                             const TrajectoryOptions& options) {
  FiducialTrajectory t = options.timing == Timing::Paper ? paperTrajectory(track, options)
                                                         : physiologicalTrajectory(track, options);
  if (options.tongue)
    t.tongue_ = tongueKnots(track, options.tongueTargets ? *options.tongueTargets : TongueTargets::builtin());
  return t;
}

Posture FiducialTrajectory::at(double t_s) const {
  Posture out;
  for (size_t p = 0; p < points_.size(); ++p) {
    const auto& ks = points_[p];
    if (ks.empty()) continue;
    if (t_s <= ks.front().t_s) {
      out.p[p] = ks.front().value;
      continue;
    }
    if (t_s >= ks.back().t_s) {
      out.p[p] = ks.back().value;
      continue;
    }
    const auto& ts = times_[p];
    const size_t i = static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t_s) - ts.begin()) - 1;
    const PointKnot& L = ks[i];
    const PointKnot& R = ks[i + 1];
    const double w = detail::hermiteWeight((t_s - L.t_s) / (R.t_s - L.t_s));
    out.p[p] = L.value + (R.value - L.value) * w;
  }
  if (!tongue_.empty()) out.tongue = tongueAt(tongue_, t_s);
  return out;
}

Posture FiducialTrajectory::velocity(double t_s) const {
  Posture out;
  for (size_t p = 0; p < points_.size(); ++p) {
    const auto& ks = points_[p];
    if (ks.size() < 2 || t_s <= ks.front().t_s || t_s >= ks.back().t_s) continue;
    const auto& ts = times_[p];
    const size_t i = static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t_s) - ts.begin()) - 1;
    const PointKnot& L = ks[i];
    const PointKnot& R = ks[i + 1];
    const double span = R.t_s - L.t_s;
    const double dw = detail::hermiteWeightSlope((t_s - L.t_s) / span) / span;
    out.p[p] = (R.value - L.value) * dw;
  }
  return out;
}

std::vector<Posture> FiducialTrajectory::sample(double fps, int64_t count) const {
  std::vector<Posture> out;
  out.reserve(static_cast<size_t>(std::max<int64_t>(count, 0)));
  for (int64_t k = 0; k < count; ++k) out.push_back(at(frameTime(k, fps)));
  return out;
}

std::string trajectoryCsv(const FiducialTrajectory& trajectory, double fps, int64_t frames) {
  std::string text = "t_s,P1x,P1y,P1z,P2x,P2y,P2z,P3x,P3y,P3z,P4x,P4y,P4z\n";
  text.reserve(static_cast<size_t>(std::max<int64_t>(frames, 0)) * 100 + text.size());
  char row[512];
  for (int64_t k = 0; k < frames; ++k) {
    const double t = frameTime(k, fps);
    const Posture p = trajectory.at(t);
    const int n =
        std::snprintf(row, sizeof row, "%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                      t, p.p[0].x, p.p[0].y, p.p[0].z, p.p[1].x, p.p[1].y, p.p[1].z, p.p[2].x, p.p[2].y,
                      p.p[2].z, p.p[3].x, p.p[3].y, p.p[3].z);
    text.append(row, static_cast<size_t>(n));
  }
  return text;
}

int64_t framesCovering(double duration_s, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw Error("frame rate must be positive and finite");
  if (!(duration_s > 0)) return 0;
  const double frames = duration_s * fps;
  const double nearest = std::round(frames);
  if (std::abs(frames - nearest) <= 1e-9 * std::max(1.0, nearest)) return static_cast<int64_t>(nearest);
  return static_cast<int64_t>(std::ceil(frames));
}

}  // namespace fala::motion
