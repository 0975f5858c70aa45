// Landmark loading: extras and sidecars, the one error naming every missing
// landmark, bad references, and the writer's round trip.
#include "fala/face/landmarks_io.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fala/core/files.h"

#include "face/gltf_builder.h"
#include "face/synthetic_head.h"
#include "support/test_support.h"

namespace fala::face {
namespace {

using Json = nlohmann::json;

// A one-mesh glTF of the synthetic head's skin.
fala::test::GltfBuilder skinGltf(const fala::test::SyntheticHead& h) {
  fala::test::GltfBuilder b;
  std::vector<float> xyz;
  for (const auto& p : h.mesh.parts[0].positions) xyz.insert(xyz.end(), {p.x, p.y, p.z});
  const int pos = b.positions(xyz);
  const int idx = b.accessor(h.mesh.parts[0].primitives[0].indices, 5125, "SCALAR",
                             h.mesh.parts[0].primitives[0].indices.size());
  b.mesh("skin", Json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", idx}}}));
  b.scene({b.node({{"name", "skinNode"}, {"mesh", 0}})});
  return b;
}

Json landmarksJson(const fala::test::SyntheticHead& h) {
  return Json::parse(landmarksToJson(h.landmarks, h.mesh));
}

TEST(Landmarks, MissingLandmarksAreAllNamedInOneError) {
  auto h = fala::test::makeSyntheticHead();
  Json j = landmarksJson(h);
  j.erase("p3");
  j.erase("f1");
  j.erase("neck");
  try {
    parseLandmarks(j.dump(), h.mesh, {}, {"head.landmarks.json", 0, ""});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("head.landmarks.json"), std::string::npos) << what;
    EXPECT_NE(what.find("missing landmarks p3, f1, neck "), std::string::npos) << what;
  }
}

TEST(Landmarks, BadReferencesNameTheKey) {
  auto h = fala::test::makeSyntheticHead();
  Json j = landmarksJson(h);
  j["p2"] = {{"mesh", "skin"}, {"vertex", 999999}};
  EXPECT_THROW(parseLandmarks(j.dump(), h.mesh, {}, {"x.json", 0, ""}), InputError);
  j = landmarksJson(h);
  j["p1"] = {{"mesh", "nose"}, {"vertex", 1}};
  try {
    parseLandmarks(j.dump(), h.mesh, {}, {"x.json", 0, ""});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "p1");
  }
  EXPECT_THROW(parseLandmarks("{not json", h.mesh, {}, {"x.json", 0, ""}), InputError);
}

TEST(Landmarks, RoundTripAndDefaults) {
  auto h = fala::test::makeSyntheticHead();
  Json j = landmarksJson(h);
  j.erase("units_per_mm");
  j.erase("tmj_axis");
  const Landmarks lm = parseLandmarks(j.dump(), h.mesh, {}, {"x.json", 0, ""});
  EXPECT_EQ(lm.p1.vertex, h.landmarks.p1.vertex);
  EXPECT_EQ(lm.jawParts, h.landmarks.jawParts);
  EXPECT_EQ(h.mesh.parts[1].role, JawRole::Jaw);
  EXPECT_EQ(h.mesh.parts[2].role, JawRole::Rigid);
  // 50 mm corners distance in a mm head: units_per_mm = 50 / 50.
  EXPECT_NEAR(lm.unitsPerMm, 1.0f, 1e-6f);
  EXPECT_NEAR(lm.tmjAxis.x, 1.0f, 1e-6f);
}

// Regression (trapped by fuzz/landmarks_fuzzer's checks): corners whose float distance overflows
// gave a NaN TMJ axis and an infinite scale; lengths are now taken in double.
TEST(Landmarks, MouthWidthOverflow) {
  auto h = fala::test::makeSyntheticHead();
  const std::string text = readFile(test::fixture("heads/landmarks_mouth_width_overflow.landmarks.json"));
  const Landmarks lm = parseLandmarks(text, h.mesh, {}, {"x.json", 0, ""});
  EXPECT_NEAR(lm.tmjAxis.x, 1.0f, 1e-6f);
  EXPECT_NEAR(lm.tmjAxis.y, 0.0f, 1e-6f);
  EXPECT_TRUE(std::isfinite(lm.unitsPerMm));
  EXPECT_NEAR(lm.unitsPerMm / 1.2e37f, 1.0f, 1e-5f);  // 6e38 / 50 mm
  Json j = Json::parse(text);
  j["tmj_axis"] = {3e38, 3e38, 0};
  EXPECT_NEAR(parseLandmarks(j.dump(), h.mesh, {}, {"x.json", 0, ""}).tmjAxis.y, std::sqrt(0.5f), 1e-6f);
  for (double bad : {1e39, 1e-50}) {
    j["units_per_mm"] = bad;  // beyond float, or 0 as a float
    EXPECT_THROW(parseLandmarks(j.dump(), h.mesh, {}, {"x.json", 0, ""}), InputError) << bad;
  }
}

TEST(Landmarks, FromMeshExtrasOrSidecar) {
  const auto dir = fala::test::scratchDir("landmarks");
  auto h = fala::test::makeSyntheticHead();
  auto b = skinGltf(h);
  Json lm = landmarksJson(h);
  lm.erase("jaw_meshes");
  lm.erase("rigid_meshes");
  for (const char* k : {"p1", "p2", "p2_mirror", "p3", "p4"}) lm[k].erase("mesh");  // mesh extras: this mesh
  b.doc["meshes"][0]["extras"] = {{"fala_landmarks", lm}};
  b.writeGlb(dir / "head.glb");
  const LoadedHead fromExtras = loadHead(dir / "head.glb");
  EXPECT_EQ(fromExtras.landmarks.p3.vertex, h.landmarks.p3.vertex);
  EXPECT_NE(fromExtras.landmarksSource.find("meshes[0]"), std::string::npos);

  // A sidecar beside the file wins over the extras.
  Json side = lm;
  side["units_per_mm"] = 2.0;
  fala::test::writeText(dir / "head.glb.landmarks.json", side.dump());
  EXPECT_FLOAT_EQ(loadHead(dir / "head.glb").landmarks.unitsPerMm, 2.0f);
  std::filesystem::remove(dir / "head.glb.landmarks.json");
  side["units_per_mm"] = 3.0;
  fala::test::writeText(dir / "head.landmarks.json", side.dump());
  EXPECT_FLOAT_EQ(loadHead(dir / "head.glb").landmarks.unitsPerMm, 3.0f);

  // No landmarks at all: one error naming them.
  auto bare = skinGltf(h);
  bare.writeGlb(dir / "bare.glb");
  try {
    loadHead(dir / "bare.glb");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bare.glb"), std::string::npos);
    EXPECT_NE(what.find("tmj_centre"), std::string::npos);
  }
}

TEST(Landmarks, DescribeHeadReportsPartsAndRig) {
  const auto dir = fala::test::scratchDir("describe");
  auto h = fala::test::makeSyntheticHead();
  auto b = skinGltf(h);
  Json lm = landmarksJson(h);
  lm["jaw_meshes"] = Json::array();
  lm["rigid_meshes"] = Json::array();
  b.doc["scenes"][0]["extras"] = {{"fala_landmarks", lm}};
  b.writeGlb(dir / "head.glb");
  const std::string text = describeHead(dir / "head.glb");
  EXPECT_NE(text.find("part 0 'skin'"), std::string::npos) << text;
  EXPECT_NE(text.find("r4 "), std::string::npos) << text;
  EXPECT_NE(text.find("scenes[0]"), std::string::npos) << text;
}

}  // namespace
}  // namespace fala::face
