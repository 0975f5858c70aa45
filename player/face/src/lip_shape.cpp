// Lip rounding with a shape (lip_shape.h, docs/face.md "Rounding").
#include "fala/face/lip_shape.h"

#include <algorithm>
#include <cmath>

namespace fala::face {

double roundingIndex(const visemes::Posture& posture, const LipShapeOptions& o) {
  // Below the onsets a posture is not rounded (the cdv [a] draws its corners in 0.5 mm).
  const double in = -posture.p[visemes::P2].x - o.roundingOnset_mm;
  const double cornersIn = std::clamp(in / (o.fullRoundingCornersIn_mm - o.roundingOnset_mm), 0.0, 1.0);
  const double protrusion = 0.5 * (posture.p[visemes::P1].z + posture.p[visemes::P3].z) - o.roundingOnset_mm;
  const double forward =
      std::clamp(protrusion / (o.fullRoundingProtrusion_mm - o.roundingOnset_mm), 0.0, 1.0);
  return 0.5 * (cornersIn + forward);
}

double labiodentalTuck(const visemes::Posture& posture, const LipShapeOptions& o) {
  auto ramp = [](double v, double onset, double full) {
    return std::clamp((v - onset) / (full - onset), 0.0, 1.0);
  };
  const double retraction =
      ramp(-posture.p[visemes::P3].z, o.tuckRetractionOnset_mm, o.tuckRetractionFull_mm);
  const double rise =
      ramp(posture.p[visemes::P3].y - posture.p[visemes::P4].y, o.tuckRiseOnset_mm, o.tuckRiseFull_mm);
  return retraction * rise;
}

double roundedGap_mm(double x_mm, double halfWidthRest_mm, double cornersIn_mm, double gapPaper_mm,
                     double gapMid_mm, double rho, const LipShapeOptions& o) {
  if (rho <= 0 || gapMid_mm <= 0) return gapPaper_mm;
  // The lip tissue between the corners is compressed toward the middle as the corners come in.
  const double halfNow = std::max(halfWidthRest_mm - cornersIn_mm, 1e-3);
  const double x = std::abs(x_mm) * halfNow / std::max(halfWidthRest_mm, 1e-3);
  const double xo = std::min(o.orificeHalfWidth_mm, halfNow);
  const double u = x / xo;
  // (1 − u²)^1.5: round in the middle, meeting the closed sides with zero slope
  // (an ellipse's vertical ends made a visible step in the lips' shading).
  const double round = gapMid_mm * std::pow(std::max(0.0, 1.0 - u * u), 1.5);
  // Only ever closes: where the ellipse would be above the lens, the lens stays.
  return std::min(gapPaper_mm, (1.0 - rho) * gapPaper_mm + rho * round);
}

double lipEdgeWeight(double y_mm, const LipShapeOptions& o) {
  const double y = std::abs(y_mm);
  if (y <= o.edgeBandFull_mm) return 1.0;
  if (y >= o.edgeBandEnd_mm) return 0.0;
  const double t = (o.edgeBandEnd_mm - y) / (o.edgeBandEnd_mm - o.edgeBandFull_mm);
  return t * t * (3.0 - 2.0 * t);
}

double lipEversion_mm(double protrusion_mm, const LipShapeOptions& options) {
  return options.evertGain * std::max(0.0, protrusion_mm - options.evertOnset_mm);
}

}  // namespace fala::face
