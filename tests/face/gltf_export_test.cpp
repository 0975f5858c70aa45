// glTF export: the default head written as .glb and .gltf reads back with
// tinygltf with the same triangles, positions and landmarks extras, and
// loads through the rig's loader.
#include "fala/face/gltf_export.h"

#include <filesystem>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include "fala/core/error.h"
#include "fala/face/default_head.h"
#include "fala/face/face_rig.h"
#include "fala/face/landmarks_io.h"

#include "support/test_support.h"

namespace fala::face {
namespace {

const DefaultHead& head() {
  static const DefaultHead h = makeDefaultHead();
  return h;
}

tinygltf::Model readBack(const std::filesystem::path& file) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = file.extension() == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, file.string())
                                             : loader.LoadASCIIFromFile(&model, &err, &warn, file.string());
  EXPECT_TRUE(ok) << err;
  return model;
}

std::vector<glm::vec3> positions(const tinygltf::Model& model, int accessor) {
  const tinygltf::Accessor& acc = model.accessors.at(accessor);
  const tinygltf::BufferView& view = model.bufferViews.at(acc.bufferView);
  const unsigned char* data = model.buffers.at(view.buffer).data.data() + view.byteOffset + acc.byteOffset;
  std::vector<glm::vec3> out(acc.count);
  std::memcpy(out.data(), data, acc.count * sizeof(glm::vec3));
  return out;
}

void checkRoundTrip(const std::filesystem::path& file) {
  writeGltf(head().mesh, head().landmarks, file);
  const tinygltf::Model model = readBack(file);
  ASSERT_EQ(model.meshes.size(), head().mesh.parts.size());
  size_t triangles = 0;
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    const MeshPart& part = head().mesh.parts[m];
    EXPECT_EQ(model.meshes[m].name, part.name);
    EXPECT_EQ(model.nodes.at(m).name, part.name);
    std::vector<glm::vec3> all;  // concatenated in primitive order
    for (const tinygltf::Primitive& prim : model.meshes[m].primitives) {
      triangles += model.accessors.at(prim.indices).count / 3;
      const std::vector<glm::vec3> p = positions(model, prim.attributes.at("POSITION"));
      all.insert(all.end(), p.begin(), p.end());
      EXPECT_EQ(prim.attributes.count("NORMAL"), 1u);
      EXPECT_EQ(prim.attributes.count("COLOR_0"), part.colors.empty() ? 0u : 1u);
    }
    // Every primitive of the default head covers a contiguous, ordered vertex
    // range, so the numbering is unchanged.
    ASSERT_EQ(all.size(), part.positions.size()) << part.name;
    for (size_t i = 0; i < all.size(); ++i)
      ASSERT_LT(glm::length(all[i] - part.positions[i]), 1e-5f) << part.name;
  }
  EXPECT_EQ(triangles, head().mesh.triangleCount());
  ASSERT_EQ(model.scenes.size(), 1u);
  const tinygltf::Value& lm = model.scenes[0].extras.Get("fala_landmarks");
  ASSERT_TRUE(lm.IsObject());
  EXPECT_EQ(lm.Get("p1").Get("mesh").Get<std::string>(), "skin");
  EXPECT_EQ(lm.Get("p1").Get("vertex").GetNumberAsInt(), head().landmarks.p1.vertex);
  EXPECT_EQ(lm.Get("p4").Get("vertex").GetNumberAsInt(), head().landmarks.p4.vertex);
  EXPECT_NEAR(lm.Get("tmj_centre").Get(2).GetNumberAsDouble(), head().landmarks.tmjCentre.z, 1e-4);
  EXPECT_EQ(lm.Get("jaw_meshes").ArrayLen(), 2u);
  EXPECT_DOUBLE_EQ(lm.Get("units_per_mm").GetNumberAsDouble(), 1.0);
  const tinygltf::Material& skin = model.materials.at(model.meshes[0].primitives[0].material);
  EXPECT_EQ(skin.name, "skin");
}

TEST(GltfExport, BinaryRoundTrip) {
  checkRoundTrip(test::scratchDir("gltf_export") / "head.glb");
}

TEST(GltfExport, EmbeddedJsonRoundTrip) {
  checkRoundTrip(test::scratchDir("gltf_export") / "head.gltf");
}

TEST(GltfExport, LoadsThroughTheRigLoaderWithTheSameLandmarks) {
  const auto file = test::scratchDir("gltf_export") / "head.glb";
  writeGltf(head().mesh, head().landmarks, file);
  const LoadedHead loaded = loadHead(file);
  EXPECT_EQ(loaded.mesh.triangleCount(), head().mesh.triangleCount());
  const Landmarks& a = loaded.landmarks;
  const Landmarks& b = head().landmarks;
  EXPECT_LT(glm::length(a.p1.position - b.p1.position), 1e-5f);
  EXPECT_LT(glm::length(a.p2.position - b.p2.position), 1e-5f);
  EXPECT_LT(glm::length(a.p4.position - b.p4.position), 1e-5f);
  EXPECT_LT(glm::length(a.tmjCentre - b.tmjCentre), 1e-5f);
  EXPECT_FLOAT_EQ(a.unitsPerMm, 1.0f);
  EXPECT_EQ(a.jawParts.size(), 2u);
  EXPECT_NO_THROW(FaceRig(loaded.mesh, loaded.landmarks));
}

TEST(GltfExport, SharedVerticesAreSplitAndLandmarksRemapped) {
  // Two primitives sharing vertex 2; the landmark on vertex 3 (second
  // primitive only) must point at its copy in the concatenated numbering.
  HeadMesh mesh;
  mesh.materials.resize(2);
  MeshPart p;
  p.name = "quad";
  p.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  p.normals.assign(4, {0, 0, 1});
  p.primitives = {{{0, 1, 2}, 0}, {{0, 2, 3}, 1}};
  mesh.parts.push_back(p);
  Landmarks lm;
  lm.p1 = {0, 3, p.positions[3]};
  lm.p2 = {0, 1, p.positions[1]};
  lm.p2Mirror = {0, 0, p.positions[0]};
  lm.p3 = {0, 2, p.positions[2]};
  lm.p4 = {-1, -1, {0, -1, 0}};
  const auto file = test::scratchDir("gltf_export") / "quad.gltf";
  writeGltf(mesh, lm, file);
  const tinygltf::Model model = readBack(file);
  ASSERT_EQ(model.meshes.at(0).primitives.size(), 2u);
  const tinygltf::Value& extras = model.scenes.at(0).extras.Get("fala_landmarks");
  EXPECT_EQ(extras.Get("p1").Get("vertex").GetNumberAsInt(),
            3 + 2);  // first primitive wrote 3 vertices; v3 is 3rd of the second
  EXPECT_EQ(extras.Get("p3").Get("vertex").GetNumberAsInt(), 2);  // first use of v2
  EXPECT_TRUE(extras.Get("p4").IsArray());
}

TEST(GltfExport, RejectsUnknownExtensionAndBadIndices) {
  const auto dir = test::scratchDir("gltf_export");
  EXPECT_THROW(writeGltf(head().mesh, head().landmarks, dir / "head.obj"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "head.obj"));
  HeadMesh bad;
  MeshPart p;
  p.name = "broken";
  p.positions = {{0, 0, 0}};
  p.normals = {{0, 0, 1}};
  p.primitives = {{{0, 0, 7}, 0}};
  bad.parts.push_back(p);
  bad.materials.resize(1);
  EXPECT_THROW(writeGltf(bad, Landmarks{}, dir / "broken.glb"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "broken.glb"));
}

TEST(HeadCommand, ExportsAndDescribesTheDefaultHead) {
  const auto file = test::scratchDir("head_cmd") / "head.glb";
  const test::RunResult exp = test::runFala({"head", "export", "-o", file.string()});
  ASSERT_EQ(exp.exitCode, 0) << exp.err;
  EXPECT_TRUE(std::filesystem::exists(file));
  const test::RunResult info = test::runFala({"head", "info", file.string()});
  ASSERT_EQ(info.exitCode, 0) << info.err;
  EXPECT_NE(info.out.find("lower_teeth"), std::string::npos) << info.out;
  const test::RunResult bad = test::runFala({"head", "export", "-o", file.string(), "--format", "obj"});
  EXPECT_NE(bad.exitCode, 0);
}

}  // namespace
}  // namespace fala::face
