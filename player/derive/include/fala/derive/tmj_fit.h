// The TMJ centre and radius fitted to the measured chin (§V.A, eq. 2–4, Figs. 6–9).
#pragma once

#include <vector>

#include <glm/vec3.hpp>

namespace fala::derive {

/// Least-squares circle in the midsagittal (y, z) plane through the chin
/// positions, in mm relative to P4 at rest (head frame: y up, z forward).
struct TmjFit {
  glm::dvec3 centreFromP4_mm{0.0};  ///< C(t0) − P4(t0): x = 0, (y, z) fitted
  double radius_mm = 0;             ///< r4 of eq. 4 (|P4(t0) − C(t0)|, the fitted radius)
  double residualRms_mm = 0;        ///< RMS of |P4 − C| − r4 over the frames
  size_t frames = 0;
  bool ok = false;  ///< false when the motion is too small to fix a centre
};

/// Geometric least squares (Gauss-Newton from the algebraic fit of Kåsa 1976)
/// of |q − C| = r over q = P4 − P4rest; the rest point itself (q = 0) is one
/// of them, weighted like `restWeight` frames, as eq. 4 defines r4 there.
TmjFit fitTmj(const std::vector<glm::dvec3>& p4FromRest_mm, double restWeight = 1.0);

/// θ4(t) − θ4(t0) (rad, eq. 2) and the translation (t_y, t_z) of eq. 3 (mm) of
/// one chin position q = P4 − P4rest, for a fitted centre.
struct TmjPoseMm {
  double deltaTheta_rad = 0;
  double ty_mm = 0;
  double tz_mm = 0;
};
TmjPoseMm tmjPose(const TmjFit& fit, const glm::dvec3& p4FromRest_mm);

}  // namespace fala::derive
