// The camera: an orbit around a target point, perspective projection.
//
// Coordinates are the head frame (DESIGN.md): x the speaker's left, y up, +z
// out of the face toward the viewer; lengths in the head's own units (the
// default head is in mm). yaw = pitch = 0 puts the eye on +z from the target,
// looking down -z at the face: the frontal view of the paper's Fig. 13.
#pragma once

#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "fala/face/landmarks.h"
#include "fala/face/mesh.h"

namespace fala::render {

/// Vertical field of view of the default frontal camera. A narrow, portrait
/// lens angle keeps perspective distortion of the nose and chin small.
inline constexpr float kDefaultFovYDeg = 20.0f;

struct Camera {
  glm::vec3 target{0.0f};  ///< orbit centre, head frame, head units
  float distance = 1.0f;   ///< eye to target, head units (> 0)
  float yaw_rad = 0.0f;    ///< about +y; positive moves the eye toward +x
  float pitch_rad = 0.0f;  ///< elevation; positive moves the eye up
  float fovY_deg = kDefaultFovYDeg;

  glm::vec3 eye() const;
  glm::mat4 view() const;
  /// Perspective for width/height `aspect`; near/far planes scale with distance.
  glm::mat4 projection(float aspect) const;
  float nearPlane() const { return distance * 0.05f; }
  float farPlane() const { return distance * 20.0f; }

  /// Live-preview controls: add to yaw/pitch (pitch kept within +-85 degrees)
  /// and scale the distance (kept within [0.05, 20] x the framed distance).
  void orbit(float dyaw_rad, float dpitch_rad);
  void zoom(float factor);
  float framedDistance = 1.0f;  ///< distance set by the framing rule (zoom limits)
};

/// Axis-aligned bounds in the head frame.
struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
  glm::vec3 centre() const { return (min + max) * 0.5f; }
  glm::vec3 size() const { return max - min; }
};

/// Bounds of every vertex of every part. Throws InputError for an empty mesh.
Bounds meshBounds(const face::HeadMesh& mesh);

/// Frontal camera on a face: `centre` (head frame) lands at the image centre
/// and a vertical extent of `faceHeight` (hairline to chin, head units) fills
/// kFaceFillOfImage of the image height at the depth of `centre` (or of the
/// width, when the image is narrower than the face's ~3:4 width:height).
Camera frameFace(glm::vec3 centre, float faceHeight, float aspect, float fovY_deg = kDefaultFovYDeg);
inline constexpr float kFaceFillOfImage = 0.66f;

/// Frontal camera on a face from its landmarks (the Fig. 13 framing): centred
/// between the nose base (F1) and the upper lip (P1); the face height is three
/// times the nose-base-to-chin (F1-P4) height, by the classical facial thirds.
/// The whole face from forehead to chin shows, with some neck below.
Camera frameFace(const face::Landmarks& landmarks, float aspect, float fovY_deg = kDefaultFovYDeg);

/// Camera presets of the protocol's [face] camera key and --camera (docs/render.md
/// "Camera presets", which states the mouth's width in pixels for each).
enum class CameraPreset {
  FullFace,      ///< frameFace(landmarks): forehead to chin, frontal (the paper's Fig. 13)
  LowerFace,     ///< nose base to below the chin, frontal: the mouth about twice as large
  ThreeQuarter,  ///< the full-face framing seen from 45° toward the speaker's left
};
/// "full", "lower", "three-quarter" → preset; InputError naming `key` otherwise.
CameraPreset parseCameraPreset(const std::string& text, const std::string& key = "camera");
const char* cameraPresetName(CameraPreset preset);
inline constexpr float kThreeQuarterYawDeg = 45.0f;
/// Lower face: centred midway between F1 and P4, showing 2.2 × the F1–P4 height.
inline constexpr float kLowerFaceExtentOfLowerThird = 2.2f;
Camera framePreset(const face::Landmarks& landmarks, float aspect, CameraPreset preset,
                   float fovY_deg = kDefaultFovYDeg);
/// Distance in pixels between the projected mouth corners (P2', P2 at rest)
/// in a widthPx × heightPx image through `camera`.
double mouthWidthPixels(const Camera& camera, const face::Landmarks& landmarks, int widthPx, int heightPx);

/// Frontal camera on a box with no landmarks: the box's front face (z = max.z)
/// fills `fill` of the image height or width, whichever limits, centred.
Camera frameBox(const Bounds& box, float aspect, float fill = 0.9f, float fovY_deg = kDefaultFovYDeg);

}  // namespace fala::render
