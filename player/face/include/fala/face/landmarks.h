// Landmarks a head needs for the rig (paper §III Fig. 2, §V), in the head's
// own units and frame after node transforms are baked.
//
// Stored in a glTF's `extras.fala_landmarks` (scene, node or mesh level) or in a
// sidecar JSON "<head>.landmarks.json" beside the file; the format is
// documented in docs/face.md. Each point is given either as a vertex
// (mesh/part name + vertex index) or as a position.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace fala::face {

/// A landmark point: a vertex of a part (preferred: it moves with the mesh)
/// or a free position.
struct LandmarkPoint {
  int part = -1;             ///< index into HeadMesh::parts, -1 for a free position
  int vertex = -1;           ///< vertex index in that part
  glm::vec3 position{0.0f};  ///< resolved rest position (always filled after loading)
};

struct Landmarks {
  LandmarkPoint p1;                     ///< upper-lip middle (outer vermilion edge)
  LandmarkPoint p2;                     ///< left mouth corner (speaker's left, +x)
  LandmarkPoint p2Mirror;               ///< right mouth corner
  LandmarkPoint p3;                     ///< lower-lip middle
  LandmarkPoint p4;                     ///< chin tip
  glm::vec3 tmjCentre{0.0f};            ///< TMJ rotation centre at rest (midsagittal)
  glm::vec3 tmjAxis{1.0f, 0.0f, 0.0f};  ///< unit rotation axis (lateral)
  glm::vec3 f1{0.0f};                   ///< columella-labial junction (bottom centre of the nose)
  glm::vec3 f3{0.0f};                   ///< lower limit of the lower-lip region (halfway cleft–chin tip)
  glm::vec3 neck{0.0f};                 ///< a point on the lower bound of the mandible region (neck)
  std::vector<int> jawParts;            ///< parts that follow the mandible rigidly (lower teeth, tongue)
  std::vector<int> rigidParts;          ///< parts that never move (upper teeth, eyes)
  /// Midpoint of the upper central incisors' edges (labial side), for the
  /// labiodental tuck (lip_shape.h); unset for heads without modelled teeth.
  std::optional<glm::vec3> upperIncisalEdge;

  /// Head units per millimetre, from the mouth width (|P2 − P2'|) against a
  /// reference adult mouth width (docs/face.md), so mm targets carry across heads.
  float unitsPerMm = 1.0f;
};

}  // namespace fala::face
