#include "fala/motion/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fala/core/error.h"
#include "hermite.h"

namespace fala::motion {

FiducialTrajectory::FiducialTrajectory(std::vector<Knot> knots) : knots_(std::move(knots)) {
  for (size_t i = 1; i < knots_.size(); ++i) {
    if (!(knots_[i].t_s > knots_[i - 1].t_s)) {
      throw Error("internal: trajectory knots not strictly increasing at " + std::to_string(knots_[i].t_s) +
                  " s (" + knots_[i].viseme + ")");
    }
  }
}

size_t FiducialTrajectory::intervalIndex(double t_s) const {
  // upper_bound: first knot strictly after t; the interval starts one before it.
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t_s,
                                   [](double t, const Knot& k) { return t < k.t_s; });
  return static_cast<size_t>(it - knots_.begin()) - 1;
}

Posture FiducialTrajectory::at(double t_s) const {
  if (knots_.empty()) return Posture{};
  if (t_s <= knots_.front().t_s) return knots_.front().posture;
  if (t_s >= knots_.back().t_s) return knots_.back().posture;
  const size_t i = intervalIndex(t_s);
  const Knot& L = knots_[i];
  const Knot& R = knots_[i + 1];
  const double w = detail::hermiteWeight((t_s - L.t_s) / (R.t_s - L.t_s));
  Posture out;
  for (int p = 0; p < visemes::kFiducialCount; ++p) out.p[p] = L.posture.p[p] + (R.posture.p[p] - L.posture.p[p]) * w;
  return out;
}

Posture FiducialTrajectory::velocity(double t_s) const {
  Posture out;
  if (knots_.size() < 2 || t_s <= knots_.front().t_s || t_s >= knots_.back().t_s) return out;
  const size_t i = intervalIndex(t_s);
  const Knot& L = knots_[i];
  const Knot& R = knots_[i + 1];
  const double span = R.t_s - L.t_s;
  const double dw = detail::hermiteWeightSlope((t_s - L.t_s) / span) / span;
  for (int p = 0; p < visemes::kFiducialCount; ++p) out.p[p] = (R.posture.p[p] - L.posture.p[p]) * dw;
  return out;
}

std::vector<Posture> FiducialTrajectory::sample(double fps, int64_t count) const {
  std::vector<Posture> out;
  out.reserve(static_cast<size_t>(std::max<int64_t>(count, 0)));
  for (int64_t k = 0; k < count; ++k) out.push_back(at(frameTime(k, fps)));
  return out;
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
