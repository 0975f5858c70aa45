// The lip regions of influence (§V.B, eq. 5–8).
#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "fala/face/face_rig.h"

namespace fala::face {

// Eq. 5's left side, x²/a² + (y² + z²)/b², in the mouth frame.
double LipSpheroid::s(const glm::dvec3& p) const {
  const glm::dvec3 d = p - centre;
  const double x = glm::dot(d, ex), y = glm::dot(d, ey), z = glm::dot(d, ez);
  return x * x / (a * a) + (y * y + z * z) / (b * b);
}

// Eq. 7. d2 + di = 0 only if the vertex is at both P2 and P_i, which the rig
// rejects; return the corner's value for safety.
double lipInterpolationD(double d2, double di) {
  const double sum = d2 + di;
  if (!(sum > 0)) return 1.0;
  return (std::cos(std::numbers::pi * d2 / sum) + 1.0) / 2.0;
}

// Eq. 8. With InnerFalloff::Printed the paper's inside branch is kept literally: R = 1 on the inner
// spheroid (S = 1) and falls to 0 at its centre (S = 0), which matches its
// text: the inner surface holds the points of maximum influence, influence
// decays away from that surface on both sides, and ceases at the outer one.
double lipFalloffR(double s, double f, InnerFalloff inside) {
  const double halfPi = std::numbers::pi / 2.0;
  if (s <= 1.0) return inside == InnerFalloff::Full ? 1.0 : std::cos((1.0 - std::max(s, 0.0)) * halfPi);
  const double f2 = f * f;
  if (s >= f2) return 0.0;
  return std::cos((s - 1.0) / (f2 - 1.0) * halfPi);
}

}  // namespace fala::face
