// libFuzzer target for the landmarks JSON reader (docs/face.md "Landmarks"),
// against a fixed head of five named parts. A fala::Error is the expected
// outcome for bad input; anything else (a crash, a sanitizer report, another
// exception) is a bug. Accepted landmarks must be usable by the rig: points
// on existing vertices, finite positions, a unit TMJ axis, a finite scale.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>

#include "fala/core/error.h"
#include "fala/face/landmarks_io.h"

namespace {

using fala::face::HeadMesh;
using fala::face::PartOrigin;

// Parts "head" (part 0, 2000 vertices on a line), "teeth", "eyeLeft",
// "eyeRight" and "tongue"; their glTF mesh and node names differ from the
// part names so that every way of naming a part is reachable.
HeadMesh makeHead(std::vector<PartOrigin>& origins) {
  HeadMesh mesh;
  const char* names[] = {"head", "teeth", "eyeLeft", "eyeRight", "tongue"};
  for (int p = 0; p < 5; ++p) {
    fala::face::MeshPart part;
    part.name = names[p];
    const int n = p == 0 ? 2000 : 3;
    for (int v = 0; v < n; ++v) {
      part.positions.emplace_back(0.001f * static_cast<float>(v) - 1.0f, 0.1f * static_cast<float>(p), 0.5f);
      part.normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
    part.primitives.push_back({{0, 1, 2}, 0});
    mesh.parts.push_back(part);
    PartOrigin origin;
    origin.node = p;
    origin.mesh = p;
    origin.nodeName = std::string("node_") + names[p];
    origin.meshName = std::string("mesh_") + names[p];
    origin.firstVertex = {0};
    origins.push_back(origin);
  }
  mesh.materials.emplace_back();
  return mesh;
}

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void checkPoint(const fala::face::LandmarkPoint& p, const HeadMesh& mesh) {
  if (!finite(p.position)) __builtin_trap();
  if (p.part < 0) return;
  if (p.part >= static_cast<int>(mesh.parts.size())) __builtin_trap();
  if (p.vertex < 0 || p.vertex >= static_cast<int>(mesh.parts[p.part].positions.size())) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static std::vector<PartOrigin> origins;
  static const HeadMesh head = makeHead(origins);
  const std::string_view json(reinterpret_cast<const char*>(data), size);
  // Without a default part (several meshes: every vertex names its mesh), then with part 0.
  for (int defaultPart : {-1, 0}) {
    HeadMesh mesh = head;  // roles are set in it
    try {
      const auto lm =
          fala::face::parseLandmarks(json, mesh, origins, {"fuzz.landmarks.json", 0, ""}, defaultPart);
      for (const auto* p : {&lm.p1, &lm.p2, &lm.p2Mirror, &lm.p3, &lm.p4}) checkPoint(*p, mesh);
      if (!finite(lm.tmjCentre) || !finite(lm.f1) || !finite(lm.f3) || !finite(lm.neck)) __builtin_trap();
      if (!finite(lm.tmjAxis) || std::fabs(glm::length(lm.tmjAxis) - 1.0f) > 1e-4f) __builtin_trap();
      if (!std::isfinite(lm.unitsPerMm) || !(lm.unitsPerMm > 0.0f)) __builtin_trap();
      for (int part : lm.jawParts)
        if (part < 0 || part >= static_cast<int>(mesh.parts.size())) __builtin_trap();
      for (int part : lm.rigidParts)
        if (part < 0 || part >= static_cast<int>(mesh.parts.size())) __builtin_trap();
    } catch (const fala::Error&) {
    }
  }
  return 0;
}
