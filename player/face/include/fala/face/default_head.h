// The project's own default head, generated entirely by code (no downloaded
// asset, no copied mesh data): docs/default-head.md.
//
// Units are MILLIMETRES (unitsPerMm = 1). Head frame of DESIGN.md: +x the
// speaker's left, y up, +z forward (out of the face). The origin is the
// stomion: the midpoint of the closed mouth cleft, between the mouth corners.
#pragma once

#include "fala/face/landmarks.h"
#include "fala/face/mesh.h"

namespace fala::face {

/// Part names of the default head, in the order they appear in HeadMesh::parts.
namespace default_head_parts {
inline constexpr const char* kSkin = "skin";                 ///< JawRole::Skin, the deformed surface
inline constexpr const char* kEyes = "eyes";                 ///< Rigid: both eyeballs
inline constexpr const char* kUpperTeeth = "upper_teeth";    ///< Rigid: upper dental arch + gum
inline constexpr const char* kLowerTeeth = "lower_teeth";    ///< Jaw: lower dental arch + gum
inline constexpr const char* kTongue = "tongue";             ///< Jaw
inline constexpr const char* kMouthCavity = "mouth_cavity";  ///< Rigid: dark inner mouth
inline constexpr const char* kEars = "ears";                 ///< Rigid: both ears
}  // namespace default_head_parts

struct DefaultHead {
  HeadMesh mesh;
  Landmarks landmarks;  ///< vertex landmarks refer to the skin part; positions filled
};

/// Builds the default head. Deterministic: every call returns identical data.
/// Takes a fraction of a second (ray casting of the skin surface).
DefaultHead makeDefaultHead();

}  // namespace fala::face
