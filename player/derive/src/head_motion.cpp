// Head-motion removal (§III: the helmet's "steady reference system attached to
// the head") and gap handling of the measured tracks.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "fala/core/error.h"
#include "fala/derive/tracks.h"

#include "linear_algebra.h"

namespace fala::derive {
namespace {

bool valid(const glm::dvec3& v) {
  return !std::isnan(v.x);
}

// OpenFace's pose_R is an X-Y-Z Euler triple: R = Rx(a) · Ry(b) · Rz(c).
std::array<double, 9> eulerXyz(double a, double b, double c) {
  const double s1 = std::sin(a), s2 = std::sin(b), s3 = std::sin(c);
  const double c1 = std::cos(a), c2 = std::cos(b), c3 = std::cos(c);
  return {c2 * c3,
          -c2 * s3,
          s2,
          c1 * s3 + c3 * s1 * s2,
          c1 * c3 - s1 * s2 * s3,
          -c2 * s1,
          s1 * s3 - c1 * c3 * s2,
          c3 * s1 + c1 * s2 * s3,
          c1 * c2};
}

void kabsch(Tracks& tr, double rest0_s, double rest1_s) {
  const size_t m = static_cast<size_t>(tr.referenceMarkers);
  std::vector<glm::dvec3> rest(m, glm::dvec3(0.0));
  std::vector<int> count(m, 0);
  for (size_t k = 0; k < tr.size(); ++k) {
    const double t = tr.time(k);
    if (t < rest0_s || t > rest1_s) continue;
    for (size_t r = 0; r < m; ++r)
      if (valid(tr.markers[k][r])) {
        rest[r] += tr.markers[k][r];
        ++count[r];
      }
  }
  for (size_t r = 0; r < m; ++r) {
    if (count[r] == 0)
      throw InputError({tr.file.string(), 0, "R" + std::to_string(r + 1) + "_x"},
                       "reference marker R" + std::to_string(r + 1) +
                           " has no sample in the rest interval, so its rest position is unknown");
    rest[r] /= count[r];
  }
  std::vector<glm::dvec3> from, to;
  for (size_t k = 0; k < tr.size(); ++k) {
    from.clear();
    to.clear();
    for (size_t r = 0; r < m; ++r)
      if (valid(tr.markers[k][r])) {
        from.push_back(tr.markers[k][r]);
        to.push_back(rest[r]);
      }
    if (from.size() < 3) {
      for (auto& p : tr.points[k]) p = glm::dvec3(kMissing);
      continue;
    }
    const RigidTransform x = fitRigid(from, to);
    tr.maxHeadRotation_deg = std::max(tr.maxHeadRotation_deg, x.angle_deg());
    glm::dvec3 c(0.0);
    for (const auto& f : from) c += x.apply(f) - f;
    tr.maxHeadTranslation_mm = std::max(tr.maxHeadTranslation_mm, glm::length(c / double(from.size())));
    for (auto& p : tr.points[k])
      if (valid(p)) p = x.apply(p);
  }
  tr.headMotionMethod = "kabsch R1..R" + std::to_string(m);
  tr.headMotionRemoved = true;
}

// X_face = Rᵀ (X_cam − T); then the camera axes (x image-right, y down, z away
// from the camera) become the head frame: the speaker's left is image-right
// (+x), up is −y, forward (towards the camera) is −z.
void openFacePose(Tracks& tr) {
  for (size_t k = 0; k < tr.size(); ++k) {
    const auto& q = tr.pose[k];
    if (std::isnan(q[0])) {
      for (auto& p : tr.points[k]) p = glm::dvec3(kMissing);
      continue;
    }
    const auto r = eulerXyz(q[0], q[1], q[2]);
    const double angle =
        std::acos(std::clamp((r[0] + r[4] + r[8] - 1) / 2, -1.0, 1.0)) * 180 / std::numbers::pi;
    tr.maxHeadRotation_deg = std::max(tr.maxHeadRotation_deg, angle);
    for (auto& p : tr.points[k]) {
      if (!valid(p)) continue;
      const glm::dvec3 d = p - glm::dvec3(q[3], q[4], q[5]);
      const glm::dvec3 f{r[0] * d.x + r[3] * d.y + r[6] * d.z, r[1] * d.x + r[4] * d.y + r[7] * d.z,
                         r[2] * d.x + r[5] * d.y + r[8] * d.z};
      p = {f.x, -f.y, -f.z};
    }
  }
  tr.headMotionMethod = "openface pose";
  tr.headMotionRemoved = true;
}

}  // namespace

glm::dvec3 RigidTransform::apply(const glm::dvec3& p) const {
  return {r[0] * p.x + r[1] * p.y + r[2] * p.z + t.x, r[3] * p.x + r[4] * p.y + r[5] * p.z + t.y,
          r[6] * p.x + r[7] * p.y + r[8] * p.z + t.z};
}

double RigidTransform::angle_deg() const {
  return std::acos(std::clamp((r[0] + r[4] + r[8] - 1) / 2, -1.0, 1.0)) * 180 / std::numbers::pi;
}

// Horn (1987), "Closed-form solution of absolute orientation using unit
// quaternions": the rotation is the eigenvector of the largest eigenvalue of
// a symmetric 4×4 matrix built from the cross-covariance of the two sets.
RigidTransform fitRigid(const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to) {
  glm::dvec3 cf(0.0), ct(0.0);
  for (size_t i = 0; i < from.size(); ++i) {
    cf += from[i];
    ct += to[i];
  }
  cf /= double(from.size());
  ct /= double(to.size());
  double s[3][3] = {};
  for (size_t i = 0; i < from.size(); ++i) {
    const glm::dvec3 a = from[i] - cf, b = to[i] - ct;
    for (int u = 0; u < 3; ++u)
      for (int v = 0; v < 3; ++v) s[u][v] += a[u] * b[v];
  }
  const double sxx = s[0][0], sxy = s[0][1], sxz = s[0][2], syx = s[1][0], syy = s[1][1], syz = s[1][2],
               szx = s[2][0], szy = s[2][1], szz = s[2][2];
  SymmetricMatrix n(4);
  n.set(0, 0, sxx + syy + szz);
  n.set(0, 1, syz - szy);
  n.set(0, 2, szx - sxz);
  n.set(0, 3, sxy - syx);
  n.set(1, 1, sxx - syy - szz);
  n.set(1, 2, sxy + syx);
  n.set(1, 3, szx + sxz);
  n.set(2, 2, -sxx + syy - szz);
  n.set(2, 3, syz + szy);
  n.set(3, 3, -sxx - syy + szz);
  const auto [values, vectors] = symmetricEigen(n);
  size_t best = 0;
  for (size_t i = 1; i < values.size(); ++i)
    if (values[i] > values[best]) best = i;
  const double q0 = vectors[best][0], qx = vectors[best][1], qy = vectors[best][2], qz = vectors[best][3];
  RigidTransform x;
  x.r = {q0 * q0 + qx * qx - qy * qy - qz * qz,
         2 * (qx * qy - q0 * qz),
         2 * (qx * qz + q0 * qy),
         2 * (qy * qx + q0 * qz),
         q0 * q0 - qx * qx + qy * qy - qz * qz,
         2 * (qy * qz - q0 * qx),
         2 * (qz * qx - q0 * qy),
         2 * (qz * qy + q0 * qx),
         q0 * q0 - qx * qx - qy * qy + qz * qz};
  x.t = ct - x.apply(cf);  // apply() adds t = 0 here
  return x;
}

void fillGaps(Tracks& tr, double maxGap_s) {
  const size_t n = tr.size();
  for (int p = 0; p < 4; ++p) {
    size_t k = 0;
    while (k < n) {
      if (valid(tr.points[k][p])) {
        ++k;
        continue;
      }
      const size_t a = k;
      while (k < n && !valid(tr.points[k][p])) ++k;
      Gap g{"P" + std::to_string(p + 1), tr.time(a), static_cast<double>(k - a) / tr.rate_hz, false};
      if (a > 0 && k < n && g.duration_s <= maxGap_s + 1e-9) {
        const glm::dvec3 l = tr.points[a - 1][p], r = tr.points[k][p];
        for (size_t j = a; j < k; ++j) {
          const double f = static_cast<double>(j - a + 1) / static_cast<double>(k - a + 1);
          tr.points[j][p] = l + (r - l) * f;
        }
        g.interpolated = true;
      }
      tr.gaps.push_back(g);
    }
  }
}

void removeHeadMotion(Tracks& tr, double rest0_s, double rest1_s, const TrackOptions& options) {
  if (tr.referenceMarkers >= 3)
    kabsch(tr, rest0_s, rest1_s);
  else if (!tr.pose.empty())
    openFacePose(tr);
  else
    tr.headMotionMethod = "none";
  fillGaps(tr, options.maxInterpolatedGap_s);
}

}  // namespace fala::derive
