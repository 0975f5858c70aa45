#include "fala/render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "fala/core/error.h"

namespace fala::render {
namespace {

constexpr float kMaxPitch_rad = 85.0f * 3.14159265f / 180.0f;
// Width:height of an adult face: bizygomatic width (~13-14 cm) over hairline-to-chin
// height (~18-19 cm) is about 0.75 (adult norms in Farkas, Anthropometry of the Head and Face, 1994).
constexpr float kFaceWidthPerHeight = 0.75f;

float halfTan(float fov_deg) {
  return std::tan(glm::radians(fov_deg) * 0.5f);
}

}  // namespace

glm::vec3 Camera::eye() const {
  const glm::vec3 dir(std::sin(yaw_rad) * std::cos(pitch_rad), std::sin(pitch_rad),
                      std::cos(yaw_rad) * std::cos(pitch_rad));
  return target + distance * dir;
}

glm::mat4 Camera::view() const {
  // Near the poles "up" would be parallel to the view direction; pitch is clamped to +-85 deg.
  return glm::lookAt(eye(), target, glm::vec3(0.0f, 1.0f, 0.0f));
}

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fovY_deg), aspect, nearPlane(), farPlane());
}

void Camera::orbit(float dyaw_rad, float dpitch_rad) {
  yaw_rad = std::remainder(yaw_rad + dyaw_rad, 2.0f * 3.14159265f);
  pitch_rad = std::clamp(pitch_rad + dpitch_rad, -kMaxPitch_rad, kMaxPitch_rad);
}

void Camera::zoom(float factor) {
  if (!(factor > 0.0f)) return;
  distance = std::clamp(distance * factor, framedDistance * 0.05f, framedDistance * 20.0f);
}

Bounds meshBounds(const face::HeadMesh& mesh) {
  Bounds b{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(std::numeric_limits<float>::lowest())};
  size_t n = 0;
  for (const face::MeshPart& part : mesh.parts) {
    for (const glm::vec3& p : part.positions) {
      b.min = glm::min(b.min, p);
      b.max = glm::max(b.max, p);
      ++n;
    }
  }
  if (n == 0) throw InputError({"", 0, "parts"}, "a head mesh with at least one vertex");
  return b;
}

Camera frameFace(glm::vec3 centre, float faceHeight, float aspect, float fovY_deg) {
  // Visible extent at the centre's depth: the face height over the fill
  // fraction, or the face width over it horizontally, whichever needs more.
  const float visibleHeight =
      std::max(faceHeight, faceHeight * kFaceWidthPerHeight / std::max(aspect, 1e-3f)) / kFaceFillOfImage;
  Camera camera;
  camera.target = centre;
  camera.fovY_deg = fovY_deg;
  camera.distance = 0.5f * visibleHeight / halfTan(fovY_deg);
  camera.framedDistance = camera.distance;
  return camera;
}

Camera frameFace(const face::Landmarks& landmarks, float aspect, float fovY_deg) {
  const glm::vec3 noseBase = landmarks.f1;
  const glm::vec3 upperLip = landmarks.p1.position;
  const glm::vec3 chin = landmarks.p4.position;
  // Facial thirds: nose base to chin is the lower third of hairline-to-chin.
  const float lowerThird = noseBase.y - chin.y;
  if (!(lowerThird > 0.0f)) {
    throw InputError({"", 0, "landmarks.f1"}, "the nose base (F1) above the chin tip (P4) in y");
  }
  const glm::vec3 centre = 0.5f * (noseBase + upperLip);
  return frameFace(centre, 3.0f * lowerThird, aspect, fovY_deg);
}

CameraPreset parseCameraPreset(const std::string& text, const std::string& key) {
  if (text == "full") return CameraPreset::FullFace;
  if (text == "lower") return CameraPreset::LowerFace;
  if (text == "three-quarter") return CameraPreset::ThreeQuarter;
  throw InputError({"", 0, key},
                   "expected a camera preset: full, lower or three-quarter; got '" + text + "'");
}

const char* cameraPresetName(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::LowerFace:
      return "lower";
    case CameraPreset::ThreeQuarter:
      return "three-quarter";
    default:
      return "full";
  }
}

Camera framePreset(const face::Landmarks& landmarks, float aspect, CameraPreset preset, float fovY_deg) {
  Camera camera = frameFace(landmarks, aspect, fovY_deg);
  if (preset == CameraPreset::LowerFace) {
    const float lowerThird = landmarks.f1.y - landmarks.p4.position.y;
    const glm::vec3 centre = 0.5f * (landmarks.f1 + landmarks.p4.position);
    camera =
        frameFace(centre, kLowerFaceExtentOfLowerThird * lowerThird * kFaceFillOfImage, aspect, fovY_deg);
  } else if (preset == CameraPreset::ThreeQuarter) {
    camera.yaw_rad = glm::radians(kThreeQuarterYawDeg);
  }
  return camera;
}

double mouthWidthPixels(const Camera& camera, const face::Landmarks& landmarks, int widthPx, int heightPx) {
  const float aspect = static_cast<float>(widthPx) / static_cast<float>(heightPx);
  const glm::mat4 m = camera.projection(aspect) * camera.view();
  auto pixel = [&](const glm::vec3& p) {
    const glm::vec4 c = m * glm::vec4(p, 1.0f);
    return glm::dvec2((c.x / c.w * 0.5 + 0.5) * widthPx, (c.y / c.w * 0.5 + 0.5) * heightPx);
  };
  const glm::dvec2 d = pixel(landmarks.p2.position) - pixel(landmarks.p2Mirror.position);
  return std::sqrt(d.x * d.x + d.y * d.y);
}

Camera frameBox(const Bounds& box, float aspect, float fill, float fovY_deg) {
  const glm::vec3 size = box.size();
  const float tanY = halfTan(fovY_deg);
  const float tanX = tanY * aspect;
  // Distance from the eye to the box's front face so that its height (or
  // width) spans `fill` of the image.
  const float toFront = std::max(size.y / (2.0f * fill * tanY), size.x / (2.0f * fill * tanX));
  Camera camera;
  camera.target = box.centre();
  camera.fovY_deg = fovY_deg;
  camera.distance = toFront + 0.5f * size.z;
  camera.framedDistance = camera.distance;
  return camera;
}

}  // namespace fala::render
