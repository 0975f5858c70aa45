// Lip contact (docs/face.md, "Lip contact"): the lips stop each other. A
// posture whose lip aperture (restLipGap_mm + P1y − P3y, mm) is negative (the
// virtual target of a bilabial closure aims beyond contact, Löfqvist & Gracco
// 1997) is resolved to contact: both lips meet halfway, and the overlap they
// aimed at is their compression. And a measure of the rendered mesh: how far
// the lower lip passes above the upper lip anywhere along the mouth.
#pragma once

#include "fala/face/face_rig.h"
#include "fala/face/mesh.h"
#include "fala/visemes/viseme.h"

namespace fala::face {

struct LipContact {
  visemes::Posture posture;   ///< the posture with the lips stopped at contact
  double compression_mm = 0;  ///< how far beyond contact the lips aimed (0: no contact pressure)
};

/// Resolves a posture's lip aperture to ≥ 0 (P1 and P3 move vertically, each half).
LipContact resolveLipContact(const visemes::Posture& posture, double restLipGap_mm);

/// The largest vertical overlap of the lips in a deformed mesh, in mm, in the
/// rig frame, the larger of: over lateral strips 1 mm wide across 90 % of the
/// mouth, the highest vertex of the lower-lip region above the lowest vertex of
/// the upper-lip region (their free edges), and the lower-lip middle vertex
/// (P3) risen toward the upper one (P1); each less the same at rest (the rest
/// head's own contact). > 0: the lower lip passes into the upper one.
double lipOverlap_mm(const FaceRig& rig, const HeadMesh& deformed);

}  // namespace fala::face
