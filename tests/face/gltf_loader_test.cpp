// glTF loading: node transforms, primitives, index and attribute types,
// materials and textures; malformed files give InputError naming the file.
#include "fala/face/gltf_loader.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fala/core/error.h"

#include "face/gltf_builder.h"
#include "support/test_support.h"

namespace fala::face {
namespace {

using fala::test::GltfBuilder;
using Json = nlohmann::json;

// One triangle (0,0,0) (1,0,0) (0,1,0) in two primitives of one mesh (u8
// indices + normalized u16 UVs + u8 COLOR_0; non-indexed), a second mesh under
// a nested node with TRS and a matrix parent.
GltfBuilder twoMeshHead() {
  GltfBuilder b;
  const std::vector<float> tri = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const int pos = b.positions(tri);
  const int idx8 = b.accessor(std::vector<uint8_t>{0, 1, 2}, 5121, "SCALAR", 3);
  const int uv16 = b.accessor(std::vector<uint16_t>{0, 0, 65535, 0, 0, 65535}, 5123, "VEC2", 3, true);
  const int col8 =
      b.accessor(std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 51}, 5121, "VEC4", 3, true);
  const int pos2 = b.positions(tri);
  b.doc["materials"] = Json::array(
      {{{"name", "skin"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1.0, 1.0}}}}}});
  b.mesh("face", Json::array({{{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv16}, {"COLOR_0", col8}}},
                               {"indices", idx8},
                               {"material", 0}},
                              {{"attributes", {{"POSITION", pos2}}}}}));
  const int pos3 = b.positions(tri);
  const int idx32 = b.accessor(std::vector<uint32_t>{0, 2, 1}, 5125, "SCALAR", 3);
  b.mesh("teeth", Json::array({{{"attributes", {{"POSITION", pos3}}}, {"indices", idx32}}}));
  const int leaf = b.node({{"name", "teethNode"},
                           {"mesh", 1},
                           {"translation", {0, 0, 5}},
                           {"rotation", {0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)}},
                           {"scale", {2, 2, 2}}});
  // Column-major matrix: translate by (10, 0, 0).
  const int parent = b.node({{"name", "group"},
                             {"children", {leaf}},
                             {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1}}});
  const int faceNode = b.node({{"name", "faceNode"}, {"mesh", 0}});
  b.scene({faceNode, parent});
  return b;
}

TEST(GltfLoader, LoadsMeshesPrimitivesAndBakesNestedTransforms) {
  const auto dir = fala::test::scratchDir("gltf");
  auto b = twoMeshHead();
  b.writeGltf(dir / "head.gltf");
  const GltfHead head = loadGltf(dir / "head.gltf");
  ASSERT_EQ(head.mesh.parts.size(), 2u);
  const MeshPart& face = head.mesh.parts[0];
  EXPECT_EQ(face.name, "face");
  EXPECT_EQ(face.positions.size(), 6u);  // two primitives' vertices concatenated
  ASSERT_EQ(face.primitives.size(), 2u);
  EXPECT_EQ(face.primitives[1].indices, (std::vector<uint32_t>{3, 4, 5}));
  ASSERT_EQ(face.uvs.size(), 6u);
  EXPECT_NEAR(face.uvs[1].x, 1.0f, 1e-6f);
  ASSERT_EQ(face.colors.size(), 6u);
  EXPECT_NEAR(face.colors[2].a, 0.2f, 1e-6f);
  EXPECT_NEAR(face.colors[4].r, 1.0f, 0.0f);  // primitive without COLOR_0: white
  EXPECT_NEAR(head.mesh.materials[face.primitives[0].material].baseColor.g, 0.25f, 1e-6f);
  EXPECT_EQ(head.mesh.materials[face.primitives[1].material].name, "default");
  // Normals were recomputed (no NORMAL attribute): +z for a CCW triangle in xy.
  EXPECT_NEAR(face.normals[0].z, 1.0f, 1e-6f);
  // teeth: v' = T(10,0,0) · T(0,0,5) · Rz(90°) · S(2) · v ; (1,0,0) -> (10, 2, 5).
  const MeshPart& teeth = head.mesh.parts[1];
  EXPECT_EQ(teeth.name, "teeth");
  EXPECT_NEAR(teeth.positions[1].x, 10.0f, 1e-5f);
  EXPECT_NEAR(teeth.positions[1].y, 2.0f, 1e-5f);
  EXPECT_NEAR(teeth.positions[1].z, 5.0f, 1e-5f);
  EXPECT_EQ(head.mesh.triangleCount(), 3u);
  EXPECT_EQ(head.mesh.vertexCount(), 9u);
}

TEST(GltfLoader, GlbAndGltfGiveTheSameMesh) {
  const auto dir = fala::test::scratchDir("glb");
  auto b = twoMeshHead();
  b.writeGlb(dir / "head.glb");
  auto c = twoMeshHead();
  c.writeGltf(dir / "head.gltf");
  const GltfHead glb = loadGltf(dir / "head.glb"), gltf = loadGltf(dir / "head.gltf");
  ASSERT_EQ(glb.mesh.parts.size(), gltf.mesh.parts.size());
  for (size_t p = 0; p < glb.mesh.parts.size(); ++p)
    EXPECT_EQ(glb.mesh.parts[p].positions, gltf.mesh.parts[p].positions);
}

TEST(GltfLoader, FromMemoryGivesTheFilesMeshAndNamesTheGivenName) {
  const auto dir = fala::test::scratchDir("memory");
  const std::string glb = twoMeshHead().glbBytes();
  { std::ofstream(dir / "head.glb", std::ios::binary).write(glb.data(), glb.size()); }
  const GltfHead file = loadGltf(dir / "head.glb"), memory = loadGltfFromMemory(glb, "memory.glb", dir);
  ASSERT_EQ(memory.mesh.parts.size(), file.mesh.parts.size());
  for (size_t p = 0; p < file.mesh.parts.size(); ++p) {
    EXPECT_EQ(memory.mesh.parts[p].positions, file.mesh.parts[p].positions);
    EXPECT_EQ(memory.mesh.parts[p].primitives.size(), file.mesh.parts[p].primitives.size());
  }
  try {
    loadGltfFromMemory(glb.substr(0, glb.size() / 2), "half.glb", dir);
    ADD_FAILURE() << "half a .glb loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("half.glb"), std::string::npos) << e.what();
  }
}

TEST(GltfLoader, DecodesBaseColorTextureToRgba8) {
  const auto dir = fala::test::scratchDir("tex");
  std::filesystem::copy_file(fala::test::fixture("heads/texture_2x2_rgba.png"), dir / "skin.png");
  auto b = twoMeshHead();
  b.doc["images"] = Json::array({{{"uri", "skin.png"}}});
  b.doc["textures"] = Json::array({{{"source", 0}}});
  b.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  b.writeGltf(dir / "head.gltf");
  const GltfHead head = loadGltf(dir / "head.gltf");
  ASSERT_EQ(head.mesh.textures.size(), 1u);
  const Texture& t = head.mesh.textures[0];
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 2);
  // Row 0: red, green; row 1: blue, white at alpha 128 (the fixture's pixels).
  EXPECT_EQ(std::vector<uint8_t>(t.rgba.begin(), t.rgba.begin() + 8),
            (std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 255}));
  EXPECT_EQ(t.rgba[15], 128);
  EXPECT_EQ(head.mesh.materials[0].texture, 0);
}

TEST(GltfLoader, KeepsRawExtras) {
  const auto dir = fala::test::scratchDir("extras");
  auto b = twoMeshHead();
  b.doc["meshes"][0]["extras"] = {{"hello", 42}};
  b.writeGlb(dir / "head.glb");
  const Json extras = Json::parse(loadGltf(dir / "head.glb").extrasJson);
  EXPECT_EQ(extras["meshes"][0]["hello"], 42);
  EXPECT_TRUE(extras["meshes"][1].is_null());
}

// Each broken file is named after its problem; the error names the file and says what is wrong.
void expectInputError(const std::filesystem::path& file, const std::string& needle) {
  try {
    loadGltf(file);
    ADD_FAILURE() << file << " loaded";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.filename().string()), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(GltfLoader, MalformedFilesGiveInputErrors) {
  const auto dir = fala::test::scratchDir("broken");
  fala::test::writeText(dir / "not_gltf.glb", "this is not a glTF file\n");
  expectInputError(dir / "not_gltf.glb", "not a glTF");

  const std::string glb = twoMeshHead().glbBytes();
  { std::ofstream(dir / "truncated.glb", std::ios::binary).write(glb.data(), glb.size() / 2); }
  expectInputError(dir / "truncated.glb", "glTF");

  auto bad = twoMeshHead();
  bad.doc["accessors"][0]["count"] = 1000;
  bad.writeGlb(dir / "accessor_past_view.glb");
  expectInputError(dir / "accessor_past_view.glb", "past the end");

  auto range = twoMeshHead();
  const int idx = range.accessor(std::vector<uint16_t>{0, 1, 7}, 5123, "SCALAR", 3);
  range.doc["meshes"][1]["primitives"][0]["indices"] = idx;
  range.writeGlb(dir / "index_out_of_range.glb");
  expectInputError(dir / "index_out_of_range.glb", "out of range");

  auto missing = twoMeshHead();
  missing.writeGltf(dir / "missing_buffer.gltf");
  std::filesystem::remove(dir / "missing_buffer.bin");
  expectInputError(dir / "missing_buffer.gltf", "missing_buffer");

  auto points = twoMeshHead();
  for (auto& m : points.doc["meshes"])
    for (auto& p : m["primitives"]) p["mode"] = 0;
  points.writeGlb(dir / "points_only.glb");
  expectInputError(dir / "points_only.glb", "no triangle");

  auto badType = twoMeshHead();
  badType.doc["accessors"][0]["type"] = "VEC2";
  badType.writeGlb(dir / "position_vec2.glb");
  expectInputError(dir / "position_vec2.glb", "accessor");

  expectInputError(dir / "does_not_exist.glb", "does_not_exist");
}

}  // namespace
}  // namespace fala::face
