// Test helper: a small synthetic face (mm, head frame) with a mouth slit, a
// jaw part and a rigid part, and its landmarks, for the rig tests.
#pragma once

#include <cmath>

#include "fala/face/landmarks.h"
#include "fala/face/mesh.h"

namespace fala::test {

struct SyntheticHead {
  face::HeadMesh mesh;
  face::Landmarks landmarks;
  int cols = 0, rows = 0;
  int vertexAt(double x_mm, double y_mm) const {  // upper copy at the slit
    const int i = static_cast<int>(std::lround((x_mm + 60.0) / 2.5));
    const int j = static_cast<int>(std::lround((y_mm + 100.0) / 2.0));
    return j * cols + i;
  }
  int lowerSlitCopy(double x_mm) const;  // lower-lip copy of a slit vertex
  std::vector<int> slitCopy;             // per column: lower copy index or -1
};

// Surface z(x, y): a forward-bulging face with protruding lips, in mm.
inline double faceDepth(double x, double y) {
  return 90.0 - 0.006 * x * x - 0.0008 * (y + 30) * (y + 30) +
         6.0 * std::exp(-(x * x / 500.0 + y * y / 120.0));
}

inline int SyntheticHead::lowerSlitCopy(double x_mm) const {
  const int i = static_cast<int>(std::lround((x_mm + 60.0) / 2.5));
  return slitCopy[i];
}

inline SyntheticHead makeSyntheticHead() {
  SyntheticHead h;
  h.cols = 49;             // x = -60 .. 60 step 2.5
  h.rows = 71;             // y = -100 .. 40 step 2
  const int slitRow = 50;  // y = 0
  face::MeshPart skin;
  skin.name = "skin";
  for (int j = 0; j < h.rows; ++j)
    for (int i = 0; i < h.cols; ++i) {
      const double x = -60 + 2.5 * i, y = -100 + 2.0 * j;
      skin.positions.emplace_back(x, y, faceDepth(x, y));
    }
  h.slitCopy.assign(h.cols, -1);
  for (int i = 0; i < h.cols; ++i) {
    const double x = -60 + 2.5 * i;
    if (std::abs(x) < 24.9) {  // the slit between the corners at x = ±25
      h.slitCopy[i] = static_cast<int>(skin.positions.size());
      skin.positions.push_back(skin.positions[slitRow * h.cols + i]);
    }
  }
  face::Primitive prim;
  for (int j = 0; j + 1 < h.rows; ++j)
    for (int i = 0; i + 1 < h.cols; ++i) {
      auto id = [&](int ii, int jj) {
        // Triangles below the slit row use the lower copies.
        if (jj == slitRow && j < slitRow && h.slitCopy[ii] >= 0) return static_cast<uint32_t>(h.slitCopy[ii]);
        return static_cast<uint32_t>(jj * h.cols + ii);
      };
      prim.indices.insert(prim.indices.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      prim.indices.insert(prim.indices.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  skin.primitives.push_back(prim);
  face::recomputeNormals(skin);
  h.mesh.parts.push_back(skin);

  auto box = [](const char* name, double y0) {
    face::MeshPart p;
    p.name = name;
    for (int k = 0; k < 8; ++k)
      p.positions.emplace_back((k & 1) ? 20 : -20, y0 + ((k & 2) ? 6 : 0), (k & 4) ? 85 : 75);
    p.primitives.push_back({{0, 1, 3, 0, 3, 2, 4, 7, 5, 4, 6, 7}, 0});
    face::recomputeNormals(p);
    return p;
  };
  h.mesh.parts.push_back(box("lower_teeth", -12));
  h.mesh.parts.push_back(box("upper_teeth", 2));
  h.mesh.materials.push_back({});

  face::Landmarks& lm = h.landmarks;
  auto vp = [&](double x, double y) {
    face::LandmarkPoint p;
    p.part = 0;
    p.vertex = h.vertexAt(x, y);
    p.position = h.mesh.parts[0].positions[p.vertex];
    return p;
  };
  lm.p1 = vp(0, 8);
  lm.p2 = vp(25, 0);
  lm.p2Mirror = vp(-25, 0);
  lm.p3 = vp(0, -8);
  lm.p4 = vp(0, -50);
  lm.tmjCentre = {0, 30, 0};
  lm.tmjAxis = {1, 0, 0};
  lm.f1 = {0, 22, static_cast<float>(faceDepth(0, 22))};
  lm.f3 = {0, -30, static_cast<float>(faceDepth(0, -30))};
  lm.neck = {0, -110, 20};
  lm.jawParts = {1};
  lm.rigidParts = {2};
  lm.unitsPerMm = 1.0f;
  return h;
}

}  // namespace fala::test
