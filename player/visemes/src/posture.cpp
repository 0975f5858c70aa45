// Posture <-> the 12 numbers P1x,P1y,P1z,…,P4z (mm, head frame of DESIGN.md).
#include "fala/visemes/viseme.h"

namespace fala::visemes {

std::array<double, 12> Posture::flat() const {
  std::array<double, 12> v{};
  for (int k = 0; k < kFiducialCount; ++k) {
    v[3 * k] = p[k].x;
    v[3 * k + 1] = p[k].y;
    v[3 * k + 2] = p[k].z;
  }
  return v;
}

Posture Posture::fromFlat(const std::array<double, 12>& v) {
  Posture out;
  for (int k = 0; k < kFiducialCount; ++k) out.p[k] = glm::dvec3(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
  return out;
}

}  // namespace fala::visemes
