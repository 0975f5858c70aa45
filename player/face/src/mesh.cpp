#include "fala/face/mesh.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace fala::face {

size_t HeadMesh::triangleCount() const {
  size_t count = 0;
  for (const MeshPart& part : parts) {
    for (const Primitive& primitive : part.primitives) count += primitive.indices.size() / 3;
  }
  return count;
}

size_t HeadMesh::vertexCount() const {
  size_t count = 0;
  for (const MeshPart& part : parts) count += part.positions.size();
  return count;
}

// Area weighting comes for free: the cross product of two edges has a length
// of twice the triangle's area, so summing unnormalised face normals weights
// each face by its area. Vertices on no triangle (or only on degenerate ones)
// keep a +z normal so shading never reads a NaN.
void recomputeNormals(MeshPart& part) {
  const size_t n = part.positions.size();
  part.normals.assign(n, glm::vec3(0.0f));
  for (const Primitive& primitive : part.primitives) {
    const std::vector<uint32_t>& idx = primitive.indices;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
      const uint32_t a = idx[t], b = idx[t + 1], c = idx[t + 2];
      if (a >= n || b >= n || c >= n) continue;
      const glm::vec3 faceNormal =
          glm::cross(part.positions[b] - part.positions[a], part.positions[c] - part.positions[a]);
      part.normals[a] += faceNormal;
      part.normals[b] += faceNormal;
      part.normals[c] += faceNormal;
    }
  }
  for (glm::vec3& normal : part.normals) {
    const float length = glm::length(normal);
    normal = (length > 0.0f && std::isfinite(length)) ? normal / length : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

}  // namespace fala::face
