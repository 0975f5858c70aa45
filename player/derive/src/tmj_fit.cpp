// The TMJ rotation centre and radius from the measured chin (§V.A, eq. 2–4).
//
// The paper takes C(t0) as known and r4 from eq. 4; with measurements only of
// P4 the centre is what must be found: the circle about C on which P4 would
// move under pure rotation. Translation (eq. 3) is the radial remainder, so the
// least-squares circle leaves exactly the translation the data need.
#include "fala/derive/tmj_fit.h"

#include <cmath>

namespace fala::derive {

TmjFit fitTmj(const std::vector<glm::dvec3>& q, double restWeight) {
  TmjFit fit;
  fit.frames = q.size();
  if (q.size() < 3) return fit;
  // Kåsa (1976): y² + z² + D y + E z + F = 0 by linear least squares,
  // the rest point (0, 0) included with weight restWeight.
  double a[3][3] = {}, b[3] = {};
  auto add = [&](double y, double z, double w) {
    const double row[3] = {y, z, 1.0}, rhs = -(y * y + z * z);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) a[i][j] += w * row[i] * row[j];
      b[i] += w * row[i] * rhs;
    }
  };
  for (const auto& p : q) add(p.y, p.z, 1.0);
  add(0, 0, restWeight);
  // 3×3 solve by Cramer's rule.
  auto det3 = [](double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double det = det3(a);
  if (std::abs(det) < 1e-12) return fit;
  double sol[3];
  for (int c = 0; c < 3; ++c) {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = j == c ? b[i] : a[i][j];
    sol[c] = det3(m) / det;
  }
  double cy = -sol[0] / 2, cz = -sol[1] / 2;
  double r = std::sqrt(std::max(0.0, cy * cy + cz * cz - sol[2]));
  // Gauss–Newton on the geometric residuals |q − C| − r.
  for (int it = 0; it < 50; ++it) {
    double h[3][3] = {}, g[3] = {};
    auto acc = [&](double y, double z, double w) {
      const double dy = y - cy, dz = z - cz, d = std::hypot(dy, dz);
      if (d <= 0) return;
      const double res = d - r, j[3] = {-dy / d, -dz / d, -1.0};
      for (int u = 0; u < 3; ++u) {
        for (int v = 0; v < 3; ++v) h[u][v] += w * j[u] * j[v];
        g[u] += w * j[u] * res;
      }
    };
    for (const auto& p : q) acc(p.y, p.z, 1.0);
    acc(0, 0, restWeight);
    const double dh = det3(h);
    if (std::abs(dh) < 1e-18) break;
    double step[3];
    for (int c = 0; c < 3; ++c) {
      double m[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[i][j] = j == c ? -g[i] : h[i][j];
      step[c] = det3(m) / dh;
    }
    cy += step[0];
    cz += step[1];
    r += step[2];
    if (std::abs(step[0]) + std::abs(step[1]) + std::abs(step[2]) < 1e-10) break;
  }
  double ss = 0;
  for (const auto& p : q) {
    const double res = std::hypot(p.y - cy, p.z - cz) - r;
    ss += res * res;
  }
  fit.centreFromP4_mm = {0.0, cy, cz};
  fit.radius_mm = r;
  fit.residualRms_mm = std::sqrt(ss / double(q.size()));
  fit.ok = std::isfinite(r) && r > 0;
  return fit;
}

TmjPoseMm tmjPose(const TmjFit& fit, const glm::dvec3& q) {
  // Radius vectors from C to P4 at rest (−C, as q = 0 there) and now (q − C).
  const double ry0 = -fit.centreFromP4_mm.y, rz0 = -fit.centreFromP4_mm.z;
  const double ry = q.y - fit.centreFromP4_mm.y, rz = q.z - fit.centreFromP4_mm.z;
  TmjPoseMm pose;
  pose.deltaTheta_rad = std::atan2(ry0 * rz - rz0 * ry, ry0 * ry + rz0 * rz);  // eq. 2, relative to t0
  const double d = std::hypot(ry, rz);
  const double excess = d - fit.radius_mm;  // eq. 3 as the radial remainder (face/src/tmj.cpp)
  pose.ty_mm = d > 0 ? excess * ry / d : 0.0;
  pose.tz_mm = d > 0 ? excess * rz / d : 0.0;
  return pose;
}

}  // namespace fala::derive
