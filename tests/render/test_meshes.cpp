#include "test_meshes.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

namespace fala::render::test {
namespace {

constexpr float kPi = 3.14159265358979f;

// Adds a quad (a, b, c, d counter-clockwise seen from outside) with a flat normal.
void quad(face::MeshPart& part, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 normal) {
  const auto base = static_cast<uint32_t>(part.positions.size());
  for (const glm::vec3& p : {a, b, c, d}) {
    part.positions.push_back(p);
    part.normals.push_back(normal);
  }
  auto& idx = part.primitives.back().indices;
  idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

}  // namespace

int addMaterial(face::HeadMesh& mesh, glm::vec4 baseColor, float specular, float roughness) {
  face::Material m;
  m.name = "m" + std::to_string(mesh.materials.size());
  m.baseColor = baseColor;
  m.specular = specular;
  m.roughness = roughness;
  mesh.materials.push_back(m);
  return static_cast<int>(mesh.materials.size()) - 1;
}

face::MeshPart sphere(glm::vec3 centre, float radius, int rings, int segments, int material) {
  face::MeshPart part;
  part.name = "sphere";
  for (int r = 0; r <= rings; ++r) {
    const float theta = kPi * static_cast<float>(r) / static_cast<float>(rings);  // from +y down
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * static_cast<float>(s) / static_cast<float>(segments);
      const glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      part.positions.push_back(centre + radius * n);
      part.normals.push_back(n);
    }
  }
  face::Primitive prim;
  prim.material = material;
  const auto stride = static_cast<uint32_t>(segments + 1);
  for (uint32_t r = 0; r < static_cast<uint32_t>(rings); ++r) {
    for (uint32_t s = 0; s < static_cast<uint32_t>(segments); ++s) {
      const uint32_t a = r * stride + s, b = a + stride;
      prim.indices.insert(prim.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
  part.primitives.push_back(std::move(prim));
  return part;
}

face::MeshPart box(glm::vec3 lo, glm::vec3 hi, int material) {
  face::MeshPart part;
  part.name = "box";
  part.primitives.push_back({{}, material});
  const float x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  quad(part, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, {0, 0, 1});   // front (+z)
  quad(part, {x1, y0, z0}, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {0, 0, -1});  // back
  quad(part, {x1, y0, z1}, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {1, 0, 0});   // +x
  quad(part, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}, {-1, 0, 0});  // -x
  quad(part, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {x0, y1, z0}, {0, 1, 0});   // top
  quad(part, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, {0, -1, 0});  // bottom
  return part;
}

face::HeadMesh sphereMesh(glm::vec3 centre, float radius, int rings, int segments) {
  face::HeadMesh mesh;
  const int skin = addMaterial(mesh, glm::vec4(0.80f, 0.55f, 0.45f, 1.0f), 0.15f, 0.6f);
  mesh.parts.push_back(sphere(centre, radius, rings, segments, skin));
  return mesh;
}

face::HeadMesh plateWithCavity(float h) {
  face::HeadMesh mesh;
  const int skin = addMaterial(mesh, glm::vec4(0.80f, 0.55f, 0.45f, 1.0f), 0.15f, 0.6f);
  const int dark = addMaterial(mesh, glm::vec4(0.01f, 0.005f, 0.005f, 1.0f), 0.0f, 1.0f);
  face::MeshPart plate;
  plate.name = "plate";
  plate.primitives.push_back({{}, skin});
  const glm::vec3 n(0, 0, 1);
  quad(plate, {-1, h, 0}, {1, h, 0}, {1, 1, 0}, {-1, 1, 0}, n);      // above the hole
  quad(plate, {-1, -1, 0}, {1, -1, 0}, {1, -h, 0}, {-1, -h, 0}, n);  // below
  quad(plate, {-1, -h, 0}, {-h, -h, 0}, {-h, h, 0}, {-1, h, 0}, n);  // left
  quad(plate, {h, -h, 0}, {1, -h, 0}, {1, h, 0}, {h, h, 0}, n);      // right
  mesh.parts.push_back(std::move(plate));
  // The cavity: a box behind the hole whose walls face inward; its front face
  // (at z = 0, exactly in the hole) is dropped so the hole stays open.
  face::MeshPart cavity = box({-h, -h, -1.0f}, {h, h, 0.0f}, dark);
  cavity.name = "cavity";
  auto& idx = cavity.primitives[0].indices;
  idx.erase(idx.begin(), idx.begin() + 6);
  for (glm::vec3& normal : cavity.normals) normal = -normal;
  mesh.parts.push_back(std::move(cavity));
  return mesh;
}

size_t triangles(const face::HeadMesh& mesh) {
  size_t n = 0;
  for (const auto& part : mesh.parts)
    for (const auto& prim : part.primitives) n += prim.indices.size() / 3;
  return n;
}

}  // namespace fala::render::test
