// Framing rules, measured on rendered frames (the projection must fill the
// stated fraction of the image) and on the orbit controls.
#include <cmath>
#include <cstdio>

#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/render/image_measures.h"
#include "fala/render/offscreen_renderer.h"

#include "test_meshes.h"

namespace fala::render {
namespace {

// A flat rectangle facing +z, centred at `c`, `w` x `h` units.
face::HeadMesh card(glm::vec3 c, float w, float h) {
  face::HeadMesh mesh;
  const int m = test::addMaterial(mesh, glm::vec4(0.7f, 0.6f, 0.5f, 1.0f));
  mesh.parts.push_back(test::box(c - glm::vec3(w / 2, h / 2, 0.0f), c + glm::vec3(w / 2, h / 2, 0.0f), m));
  return mesh;
}

PixelRect rendered(OffscreenRenderer& r, const face::HeadMesh& mesh, const Camera& cam) {
  r.setMesh(mesh);
  const Image img = r.render(cam);
  auto box = foregroundBounds(img.rgba, img.width, img.height, r.renderer().lighting().background);
  EXPECT_TRUE(box.has_value());
  return box.value_or(PixelRect{});
}

TEST(Camera, FrameBoxFillsTheLimitingDimension) {
  OffscreenRenderer r;
  // A 2 x 1 x 1 box off the origin: at 4:3 the width limits, its front face spans half the image width.
  face::HeadMesh mesh;
  const int m = test::addMaterial(mesh, glm::vec4(0.7f, 0.6f, 0.5f, 1.0f));
  mesh.parts.push_back(test::box({9.0f, -3.5f, 2.5f}, {11.0f, -2.5f, 3.5f}, m));
  const PixelRect b = rendered(r, mesh, frameBox(meshBounds(mesh), r.aspect(), 0.5f));
  EXPECT_NEAR(b.width, 0.5 * 640, 2.0);
  EXPECT_NEAR(b.height, 0.5 * 640 / 2, 2.0);
  EXPECT_NEAR(b.x + b.width / 2.0, 320.0, 1.5);
  EXPECT_NEAR(b.y + b.height / 2.0, 240.0, 1.5);
}

TEST(Camera, FrameBoxTallBoxIsHeightLimited) {
  OffscreenRenderer r;
  face::HeadMesh mesh;
  const int m = test::addMaterial(mesh, glm::vec4(0.7f, 0.6f, 0.5f, 1.0f));
  mesh.parts.push_back(test::box({-0.5f, -1.0f, -0.5f}, {0.5f, 1.0f, 0.5f}, m));
  const PixelRect b = rendered(r, mesh, frameBox(meshBounds(mesh), r.aspect(), 0.75f));
  EXPECT_NEAR(b.height, 0.75 * 480, 2.0);
  EXPECT_NEAR(b.width, 0.75 * 480 / 2, 2.0);
}

TEST(Camera, FrameFaceFillsTheStatedShareOfTheHeight) {
  OffscreenRenderer r;
  const glm::vec3 centre(3.0f, 140.0f, 95.0f);  // mm, like a real head
  const float faceHeight_mm = 185.0f;
  const PixelRect b = rendered(r, card(centre, 0.75f * faceHeight_mm, faceHeight_mm),
                               frameFace(centre, faceHeight_mm, r.aspect()));
  EXPECT_NEAR(b.height, kFaceFillOfImage * 480, 2.0);
  EXPECT_NEAR(b.y + b.height / 2.0, 240.0, 1.5);
}

TEST(Camera, FrameFaceInPortraitIsWidthLimited) {
  OffscreenOptions options;
  options.width = 320;
  options.height = 640;
  OffscreenRenderer r(options);
  const float faceHeight = 1.0f;
  const PixelRect b = rendered(r, card(glm::vec3(0.0f), 0.75f * faceHeight, faceHeight),
                               frameFace(glm::vec3(0.0f), faceHeight, r.aspect()));
  EXPECT_NEAR(b.width, kFaceFillOfImage * 320, 2.0);
  EXPECT_LT(b.height, 640);
}

TEST(Camera, FrameFaceFromLandmarksUsesTheFacialThirds) {
  face::Landmarks lm;
  lm.f1 = {0.0f, 10.0f, 95.0f};            // nose base
  lm.p1.position = {0.0f, -2.0f, 96.0f};   // upper lip
  lm.p4.position = {0.0f, -50.0f, 90.0f};  // chin tip: lower third is 60 mm, face 180 mm
  const Camera cam = frameFace(lm, 4.0f / 3.0f);
  EXPECT_FLOAT_EQ(cam.target.y, 4.0f);
  EXPECT_FLOAT_EQ(cam.target.z, 95.5f);
  const float visible = 2.0f * cam.distance * std::tan(glm::radians(cam.fovY_deg) / 2.0f);
  EXPECT_NEAR(visible, 180.0f / kFaceFillOfImage, 1e-3f);
  EXPECT_FLOAT_EQ(cam.yaw_rad, 0.0f);
  lm.f1.y = -60.0f;  // nose below the chin
  EXPECT_THROW(frameFace(lm, 1.0f), InputError);
}

TEST(Camera, FrontalCameraLooksDownMinusZ) {
  Camera cam = frameFace(glm::vec3(0.0f, 0.0f, 0.0f), 1.0f, 1.0f);
  EXPECT_NEAR(cam.eye().x, 0.0f, 1e-6f);
  EXPECT_GT(cam.eye().z, 0.0f);
  cam.orbit(0.5f, 0.0f);
  EXPECT_GT(cam.eye().x, 0.0f) << "positive yaw moves the eye toward +x";
  EXPECT_NEAR(glm::length(cam.eye() - cam.target), cam.distance, 1e-5f);
  cam.orbit(0.0f, 10.0f);
  EXPECT_LE(cam.pitch_rad, glm::radians(85.0f) + 1e-6f);
  const float d = cam.distance;
  cam.zoom(0.5f);
  EXPECT_FLOAT_EQ(cam.distance, 0.5f * d);
  cam.zoom(1e-9f);
  EXPECT_FLOAT_EQ(cam.distance, 0.05f * cam.framedDistance);
  cam.zoom(-1.0f);  // ignored
  EXPECT_FLOAT_EQ(cam.distance, 0.05f * cam.framedDistance);
}

TEST(Camera, MeshBoundsOfAnEmptyMeshIsAnInputError) {
  EXPECT_THROW(meshBounds(face::HeadMesh{}), InputError);
  const Bounds b = meshBounds(test::sphereMesh(glm::vec3(1.0f, 2.0f, 3.0f), 0.5f));
  EXPECT_NEAR(b.min.x, 0.5f, 1e-5f);
  EXPECT_NEAR(b.max.y, 2.5f, 1e-5f);
}

// Camera presets (docs/render.md "Camera presets"): the mouth's width in
// pixels at 640x480 for a face with a 50 mm mouth and a 60 mm lower third.
TEST(Camera, PresetsFrameTheMouthAtTheDocumentedSizes) {
  face::Landmarks lm;
  lm.f1 = {0.0f, 10.0f, 95.0f};
  lm.p1.position = {0.0f, -2.0f, 96.0f};
  lm.p2.position = {25.0f, -5.0f, 88.0f};
  lm.p2Mirror.position = {-25.0f, -5.0f, 88.0f};
  lm.p4.position = {0.0f, -50.0f, 90.0f};
  const float aspect = 640.0f / 480.0f;
  const double full = mouthWidthPixels(framePreset(lm, aspect, CameraPreset::FullFace), lm, 640, 480);
  const double lower = mouthWidthPixels(framePreset(lm, aspect, CameraPreset::LowerFace), lm, 640, 480);
  const double three = mouthWidthPixels(framePreset(lm, aspect, CameraPreset::ThreeQuarter), lm, 640, 480);
  std::printf("mouth width px at 640x480: full %.1f, lower %.1f, three-quarter %.1f\n", full, lower, three);
  // Full face: 480 px show 180 / 0.66 = 273 mm, so 50 mm is about 88 px
  // (perspective makes the nearer mouth a little larger).
  EXPECT_NEAR(full, 480.0 * 50.0 / (180.0 / kFaceFillOfImage), 6.0);
  // Lower face: 2.2 x 60 mm = 132 mm in 480 px: about 182 px.
  EXPECT_NEAR(lower, 480.0 * 50.0 / (kLowerFaceExtentOfLowerThird * 60.0), 12.0);
  // Three-quarter: the corners' line foreshortened by about cos 45°.
  EXPECT_NEAR(three / full, std::cos(glm::radians(kThreeQuarterYawDeg)), 0.08);
  EXPECT_EQ(parseCameraPreset("three-quarter"), CameraPreset::ThreeQuarter);
  EXPECT_STREQ(cameraPresetName(CameraPreset::LowerFace), "lower");
  EXPECT_THROW(parseCameraPreset("profile", "face.camera"), InputError);
}

}  // namespace
}  // namespace fala::render
