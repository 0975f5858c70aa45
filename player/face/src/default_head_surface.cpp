// Parametric closed surfaces for the default head's small parts (eyes, teeth,
// tongue, mouth cavity, ears).
#include <glm/geometric.hpp>

#include "default_head_internal.h"

namespace fala::face::detail {

void addClosedSurface(MeshPart& part, int nu, int nv, const SurfaceFn& f, const ColourFn& colour,
                      int material, bool outward) {
  const uint32_t base = static_cast<uint32_t>(part.positions.size());
  auto push = [&](float u, float v) {
    part.positions.push_back(f(u, v));
    if (colour) part.colors.push_back(colour(u, v));
  };
  push(0.0f, 0.0f);  // pole v = 0
  for (int j = 1; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) push(static_cast<float>(i) / nu, static_cast<float>(j) / nv);
  }
  push(0.0f, 1.0f);  // pole v = 1
  const uint32_t last = static_cast<uint32_t>(part.positions.size() - 1);
  auto ring = [&](int j, int i) { return base + 1 + static_cast<uint32_t>((j - 1) * nu + (i % nu)); };

  Primitive prim;
  prim.material = material;
  for (int i = 0; i < nu; ++i) {
    prim.indices.insert(prim.indices.end(), {base, ring(1, i), ring(1, i + 1)});
    prim.indices.insert(prim.indices.end(), {last, ring(nv - 1, i + 1), ring(nv - 1, i)});
  }
  for (int j = 1; j + 1 < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      prim.indices.insert(prim.indices.end(), {ring(j, i), ring(j + 1, i), ring(j, i + 1)});
      prim.indices.insert(prim.indices.end(), {ring(j, i + 1), ring(j + 1, i), ring(j + 1, i + 1)});
    }
  }
  part.primitives.push_back(std::move(prim));
  glm::vec3 centre(0.0f);
  for (uint32_t v = base; v <= last; ++v) centre += part.positions[v];
  centre /= static_cast<float>(last - base + 1);
  orientAll(part, part.primitives.size() - 1, centre, outward);
}

void orientAll(MeshPart& part, size_t primitive, const glm::vec3& centre, bool outward) {
  std::vector<uint32_t>& idx = part.primitives[primitive].indices;
  const auto& p = part.positions;
  long votes = 0;
  for (size_t t = 0; t + 2 < idx.size(); t += 3) {
    const glm::vec3 n = glm::cross(p[idx[t + 1]] - p[idx[t]], p[idx[t + 2]] - p[idx[t]]);
    const glm::vec3 away = (p[idx[t]] + p[idx[t + 1]] + p[idx[t + 2]]) / 3.0f - centre;
    votes += glm::dot(n, away) >= 0.0f ? 1 : -1;
  }
  if ((votes >= 0) != outward) {
    for (size_t t = 0; t + 2 < idx.size(); t += 3) std::swap(idx[t + 1], idx[t + 2]);
  }
}

}  // namespace fala::face::detail
