#include "fala/face/lip_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace fala::face {

LipContact resolveLipContact(const visemes::Posture& posture, double restLipGap_mm) {
  LipContact c{posture, 0.0};
  const double aperture = restLipGap_mm + posture.p[visemes::P1].y - posture.p[visemes::P3].y;
  if (aperture >= 0) return c;
  c.compression_mm = -aperture;
  c.posture.p[visemes::P1].y += 0.5 * c.compression_mm;
  c.posture.p[visemes::P3].y -= 0.5 * c.compression_mm;
  return c;
}

namespace {

// Per 1-mm lateral strip between the corners: the lowest upper-lip and the
// highest lower-lip vertex (rig frame, head units); the worst overlap in mm.
double worstOverlap(const FaceRig& rig, const HeadMesh& mesh) {
  const double mm = rig.unitsPerMm();
  const double halfWidth = rig.upperLip().a;  // half the corner distance, head units
  const int strips = std::max(1, static_cast<int>(2 * halfWidth / mm * 0.9));
  std::vector<double> upperLow(static_cast<size_t>(strips), std::numeric_limits<double>::infinity());
  std::vector<double> lowerHigh(static_cast<size_t>(strips), -std::numeric_limits<double>::infinity());
  for (size_t part = 0; part < mesh.parts.size(); ++part) {
    const auto& positions = mesh.parts[part].positions;
    for (size_t v = 0; v < positions.size(); ++v) {
      const VertexWeights w = rig.weights({static_cast<int>(part), static_cast<int>(v)});
      if (w.region != 1 && w.region != 3) continue;
      const glm::dvec3 local = rig.frame().toLocal(glm::dvec3(positions[v]));
      const double x = (local.x + 0.9 * halfWidth) / (1.8 * halfWidth);  // 0..1 across 90 % of the mouth
      if (x < 0 || x >= 1) continue;
      const size_t s = static_cast<size_t>(x * strips);
      if (w.region == 1) upperLow[s] = std::min(upperLow[s], local.y);
      if (w.region == 3) lowerHigh[s] = std::max(lowerHigh[s], local.y);
    }
  }
  double worst = -std::numeric_limits<double>::infinity();
  for (int s = 0; s < strips; ++s)
    if (std::isfinite(upperLow[static_cast<size_t>(s)]) && std::isfinite(lowerHigh[static_cast<size_t>(s)]))
      worst = std::max(worst, (lowerHigh[static_cast<size_t>(s)] - upperLow[static_cast<size_t>(s)]) / mm);
  return std::isfinite(worst) ? worst : 0.0;
}

// How far the lower-lip middle vertex (P3) is above the upper-lip one (P1), mm (rig frame).
double fiducialOverlap(const FaceRig& rig, const HeadMesh& mesh) {
  auto y = [&](RigFiducial f) {
    const VertexRef v = rig.fiducialVertex(f);
    return rig.frame()
        .toLocal(glm::dvec3(mesh.parts[static_cast<size_t>(v.part)].positions[static_cast<size_t>(v.vertex)]))
        .y;
  };
  return (y(kP3) - y(kP1)) / rig.unitsPerMm();
}

}  // namespace

double lipOverlap_mm(const FaceRig& rig, const HeadMesh& deformed) {
  const double strips = worstOverlap(rig, deformed) - std::max(0.0, worstOverlap(rig, rig.rest()));
  const double middles = fiducialOverlap(rig, deformed) - fiducialOverlap(rig, rig.rest());
  return std::max(strips, middles);
}

}  // namespace fala::face
