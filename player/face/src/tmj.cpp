// The mandible's rotation and translation from the chin trajectory (§V.A, eq. 2–4).
#include <cmath>

#include "fala/face/face_rig.h"

namespace fala::face {

// Rig coordinates: origin at the TMJ centre C(t0), so c_y(t0) = c_z(t0) = 0
// in eq. 2–4 and (y, z) is the midsagittal plane.
TmjModel::TmjModel(const glm::dvec3& p4Rest) : p4Rest_(p4Rest) {
  r4_ = std::hypot(p4Rest.y, p4Rest.z);      // eq. 4
  theta0_ = std::atan2(p4Rest.z, p4Rest.y);  // eq. 2 at t0
}

TmjPose TmjModel::pose(const glm::dvec3& p4Displacement) const {
  const glm::dvec3 p4 = p4Rest_ + p4Displacement;
  TmjPose pose;
  // Eq. 2 as atan2(z, y): the quadrant is kept, so that r4·(cos θ, sin θ) is
  // the rest radius turned onto P4(t)'s direction.
  pose.theta_rad = std::atan2(p4.z, p4.y);
  // θ4(t) − θ4(t0) as the signed angle between the rest and current radius
  // vectors: no ±π wrap where P4 passes straight below C.
  const double cross = p4Rest_.y * p4.z - p4Rest_.z * p4.y;
  const double dot = p4Rest_.y * p4.y + p4Rest_.z * p4.z;
  pose.deltaTheta_rad = std::atan2(cross, dot);
  // Eq. 3 with r4 from eq. 4; at rest t_y(t0) = t_z(t0) = 0 by construction.
  // Written as the radial remainder (|P4 − C| − r4) along P4's direction,
  // which equals y4 − r4 cos θ4, z4 − r4 sin θ4 and is exactly 0 at rest.
  const double radius = std::hypot(p4.y, p4.z);
  const double excess = radius - r4_;
  pose.translation.y = radius > 0 ? excess * (p4.y / radius) : -r4_;
  pose.translation.z = radius > 0 ? excess * (p4.z / radius) : 0.0;
  // The rotation is about the lateral axis, so P4's lateral displacement is
  // carried by the translation alone.
  pose.translation.x = p4Displacement.x;
  return pose;
}

}  // namespace fala::face
