// What the renderer draws, measured on the pixels: lit sphere over the
// backdrop, depth order, a dark cavity through a hole, per-frame updates.
#include <cmath>

#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/render/image_measures.h"
#include "fala/render/offscreen_renderer.h"

#include "test_meshes.h"

namespace fala::render {
namespace {

bool isBackground(const Image& img, int x, int y, const Lighting& l) {
  const uint8_t* p = img.pixel(x, y);
  return p[0] == l.background[0] && p[1] == l.background[1] && p[2] == l.background[2] && p[3] == 255;
}

PixelRect square(int cx, int cy, int half) {
  return {cx - half, cy - half, 2 * half, 2 * half};
}

TEST(HeadRenderer, SphereIsLitWhereExpectedAndBackdropElsewhere) {
  OffscreenRenderer r;
  const face::HeadMesh mesh = test::sphereMesh();
  r.setMesh(mesh);
  const Image img = r.render(frameBox(meshBounds(mesh), r.aspect(), 0.8f));
  const Lighting& l = r.renderer().lighting();
  ASSERT_EQ(img.rgba.size(), 640u * 480u * 4u);
  for (auto [x, y] : {std::pair{0, 0}, {639, 0}, {0, 479}, {639, 479}, {20, 240}, {620, 240}}) {
    EXPECT_TRUE(isBackground(img, x, y, l)) << x << "," << y;
  }
  EXPECT_FALSE(isBackground(img, 320, 240, l));
  // Skin-toned: red above green above blue at the centre.
  const uint8_t* c = img.pixel(320, 240);
  EXPECT_GT(c[0], c[1]);
  EXPECT_GT(c[1], c[2]);
  // The key light is at the viewer's upper left: that side is brighter than the lower right.
  const double upperLeft = meanLuma(img.rgba, 640, 480, square(320 - 80, 240 - 80, 10));
  const double lowerRight = meanLuma(img.rgba, 640, 480, square(320 + 80, 240 + 80, 10));
  EXPECT_GT(upperLeft, lowerRight + 20.0);
  // No pixel of the sphere is clipped to white or crushed to black.
  EXPECT_LT(meanLuma(img.rgba, 640, 480, square(320, 240, 100)), 250.0);
  EXPECT_EQ(darkPixelCount(img.rgba, 640, 480, square(320, 240, 100), 5.0f), 0u);
}

TEST(HeadRenderer, ImageRowZeroIsTheTop) {
  OffscreenRenderer r;
  face::HeadMesh mesh = test::sphereMesh(glm::vec3(0.0f), 1.0f);
  mesh.parts.push_back(
      test::box({-0.2f, 2.0f, -0.2f}, {0.2f, 2.4f, 0.2f}, 0));  // a block above the sphere (+y)
  r.setMesh(mesh);
  const Image img = r.render(frameBox(meshBounds(mesh), r.aspect(), 0.8f));
  const auto box = foregroundBounds(img.rgba, 640, 480, r.renderer().lighting().background);
  ASSERT_TRUE(box.has_value());
  // The block is the highest thing; the foreground starts near the top row and the sphere's bottom is lower.
  EXPECT_LT(box->y, 480 * 0.2);
  EXPECT_FALSE(isBackground(img, 320, box->y + 5, r.renderer().lighting()));
}

TEST(HeadRenderer, NearBoxOccludesFarBoxWhateverTheDrawOrder) {
  for (bool nearFirst : {true, false}) {
    face::HeadMesh mesh;
    const int red = test::addMaterial(mesh, glm::vec4(0.8f, 0.05f, 0.05f, 1.0f));
    const int green = test::addMaterial(mesh, glm::vec4(0.05f, 0.8f, 0.05f, 1.0f));
    face::MeshPart nearBox = test::box({-0.5f, -0.5f, 0.5f}, {0.5f, 0.5f, 1.0f}, red);
    face::MeshPart farBox = test::box({-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, -0.5f}, green);
    mesh.parts = nearFirst ? std::vector{nearBox, farBox} : std::vector{farBox, nearBox};
    OffscreenRenderer r;
    r.setMesh(mesh);
    const Image img = r.render(frameBox(meshBounds(mesh), r.aspect(), 0.8f));
    const uint8_t* centre = img.pixel(320, 240);
    // Linear 0.05 encodes to sRGB ~63 and the white highlight adds to every channel: compare channels.
    EXPECT_GT(centre[0], centre[1] + 80) << "near first: " << nearFirst;
    // Beyond the near box but inside the far one: green.
    const uint8_t* side = img.pixel(320 + 140, 240);
    EXPECT_GT(side[1], side[0] + 80) << "near first: " << nearFirst;
  }
}

TEST(HeadRenderer, DarkCavitySeenThroughAHoleIsDark) {
  OffscreenRenderer r;
  const face::HeadMesh mesh = test::plateWithCavity(0.3f);
  r.setMesh(mesh);
  const Image img = r.render(frameBox(meshBounds(mesh), r.aspect(), 0.9f));
  // The plate (2 units, z = 0 is the box's front) spans 0.9 * 480 = 432 px; the hole 0.3/1 of that half-size.
  const int holeHalf_px = static_cast<int>(0.3 * 0.9 * 480 / 2);
  const PixelRect hole = square(320, 240, holeHalf_px - 4);
  EXPECT_GT(darkAreaFraction(img.rgba, 640, 480, hole), 0.99);
  const PixelRect plate = {320 - 150, 240 - 200, 300, 60};  // above the hole, on the skin
  EXPECT_EQ(darkAreaFraction(img.rgba, 640, 480, plate), 0.0);
  // The dark area over a region holding the whole hole is the hole's share of it (within 4 %).
  const PixelRect around = square(320, 240, 100);
  const double expected = std::pow(2.0 * 0.3 * 0.9 * 480 / 2, 2) / (200.0 * 200.0);
  EXPECT_NEAR(darkAreaFraction(img.rgba, 640, 480, around), expected, 0.04 * expected);
}

TEST(HeadRenderer, UpdatedPositionsMoveTheImage) {
  OffscreenRenderer r;
  face::HeadMesh mesh = test::sphereMesh();
  r.setMesh(mesh);
  const Camera cam = frameBox(meshBounds(mesh), r.aspect(), 0.5f);
  const Image before = r.render(cam);
  EXPECT_EQ(r.updateMesh(mesh), 0u) << "unchanged parts are not uploaded";
  const std::vector<glm::vec3> rest = mesh.parts[0].positions;

  for (glm::vec3& p : mesh.parts[0].positions) p.x += 0.5f;
  EXPECT_EQ(r.updateMesh(mesh), 1u);
  const Image after = r.render(cam);
  const uint8_t* bg = r.renderer().lighting().background;
  const auto b0 = foregroundBounds(before.rgba, 640, 480, bg);
  const auto b1 = foregroundBounds(after.rgba, 640, 480, bg);
  ASSERT_TRUE(b0 && b1);
  // 0.5 units at the sphere centre's depth, in pixels: (H/2) / (d tan(fov/2)) per unit.
  const double pxPerUnit = 240.0 / (cam.distance * std::tan(glm::radians(cam.fovY_deg) / 2.0));
  const double shift = (b1->x + b1->width / 2.0) - (b0->x + b0->width / 2.0);
  EXPECT_NEAR(shift, 0.5 * pxPerUnit, 3.0);
  EXPECT_NEAR(b1->y, b0->y, 1.0);

  mesh.parts[0].positions = rest;  // exactly (x + 0.5 − 0.5 need not round back to x)
  r.updateMesh(mesh);
  EXPECT_EQ(r.render(cam).rgba, before.rgba) << "restoring the positions restores the frame";
}

TEST(HeadRenderer, UpdatePartChecksItsArguments) {
  OffscreenRenderer r;
  face::HeadMesh mesh = test::sphereMesh();
  r.setMesh(mesh);
  EXPECT_THROW(r.renderer().updatePart(1, mesh.parts[0].positions, mesh.parts[0].normals), InputError);
  std::vector<glm::vec3> shorter(mesh.parts[0].positions.begin(), mesh.parts[0].positions.end() - 1);
  EXPECT_THROW(r.renderer().updatePart(0, shorter, shorter), InputError);
  face::HeadMesh twoParts = mesh;
  twoParts.parts.push_back(mesh.parts[0]);
  EXPECT_THROW(r.updateMesh(twoParts), InputError);
}

TEST(HeadRenderer, InconsistentMeshesAreInputErrors) {
  OffscreenRenderer r;
  face::HeadMesh badIndex = test::sphereMesh();
  badIndex.parts[0].primitives[0].indices[5] = 1000000;
  EXPECT_THROW(r.setMesh(badIndex), InputError);
  face::HeadMesh badNormals = test::sphereMesh();
  badNormals.parts[0].normals.pop_back();
  EXPECT_THROW(r.setMesh(badNormals), InputError);
  face::HeadMesh badMaterial = test::sphereMesh();
  badMaterial.parts[0].primitives[0].material = 3;
  EXPECT_THROW(r.setMesh(badMaterial), InputError);
  face::HeadMesh badTexture = test::sphereMesh();
  badTexture.textures.push_back({4, 4, std::vector<uint8_t>(10)});
  EXPECT_THROW(r.setMesh(badTexture), InputError);
  try {
    r.setMesh(badNormals);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("normals"), std::string::npos) << e.what();
  }
}

TEST(HeadRenderer, VertexColoursAndTexturesModulateTheAlbedo) {
  face::HeadMesh mesh = test::sphereMesh();
  mesh.materials[0].baseColor = glm::vec4(1.0f);
  OffscreenRenderer r;
  r.setMesh(mesh);
  const Camera cam = frameBox(meshBounds(mesh), r.aspect(), 0.8f);
  const Image white = r.render(cam);
  // Blue vertex colours turn the sphere blue.
  mesh.parts[0].colors.assign(mesh.parts[0].positions.size(), glm::vec4(0.1f, 0.1f, 0.9f, 1.0f));
  r.setMesh(mesh);
  const Image blue = r.render(cam);
  EXPECT_GT(blue.pixel(320, 240)[2], blue.pixel(320, 240)[0] + 80);
  // A 1x1 mid-grey sRGB texture (128) halves-ish the brightness against white.
  mesh.parts[0].colors.clear();
  mesh.parts[0].uvs.assign(mesh.parts[0].positions.size(), glm::vec2(0.5f));
  mesh.textures.push_back({1, 1, {128, 128, 128, 255}});
  mesh.materials[0].texture = 0;
  r.setMesh(mesh);
  const Image grey = r.render(cam);
  EXPECT_LT(grey.pixel(320, 240)[1] + 40, white.pixel(320, 240)[1]);
}

TEST(HeadRenderer, BackFaceCullingKeepsClosedMeshesAndDropsInvertedOnes) {
  face::HeadMesh mesh = test::sphereMesh();  // counter-clockwise seen from outside
  OffscreenRenderer plain;
  plain.setMesh(mesh);
  OffscreenOptions options;
  options.cullBackFaces = true;
  OffscreenRenderer culled(options);
  culled.setMesh(mesh);
  const Camera cam = frameBox(meshBounds(mesh), plain.aspect(), 0.8f);
  EXPECT_EQ(plain.render(cam).rgba, culled.render(cam).rgba) << "a closed mesh looks the same";
  // Reversed winding: every visible face is now a back face and vanishes.
  for (uint32_t i = 0; i + 2 < mesh.parts[0].primitives[0].indices.size(); i += 3) {
    std::swap(mesh.parts[0].primitives[0].indices[i + 1], mesh.parts[0].primitives[0].indices[i + 2]);
  }
  culled.setMesh(mesh);
  const Image img = culled.render(cam);
  EXPECT_FALSE(isBackground(img, 320, 240, culled.renderer().lighting())) << "the inside (far side) shows";
  plain.setMesh(mesh);
  EXPECT_NE(plain.render(cam).rgba, img.rgba);
}

TEST(HeadRenderer, MsaaSmoothsEdgesOnly) {
  const face::HeadMesh mesh = test::sphereMesh();
  OffscreenRenderer plain;
  plain.setMesh(mesh);
  OffscreenOptions options;
  options.samples = 4;
  OffscreenRenderer msaa(options);
  msaa.setMesh(mesh);
  const Camera cam = frameBox(meshBounds(mesh), plain.aspect(), 0.8f);
  const Image a = plain.render(cam), b = msaa.render(cam), b2 = msaa.render(cam);
  EXPECT_EQ(b.rgba, b2.rgba);
  const size_t differing = differingPixelCount(a.rgba, b.rgba);
  EXPECT_GT(differing, 100u);               // the silhouette (about 2 pi 190 px long) is antialiased
  EXPECT_LT(differing, 640u * 480u / 20u);  // but the shading inside is the same
}

}  // namespace
}  // namespace fala::render
