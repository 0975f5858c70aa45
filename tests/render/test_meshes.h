// Small synthetic meshes for the render tests (no dependency on the head
// generator). Head frame: y up, +z toward the viewer; arbitrary units.
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "fala/face/mesh.h"

namespace fala::render::test {

/// Appends a material and returns its index.
int addMaterial(face::HeadMesh& mesh, glm::vec4 baseColor, float specular = 0.2f, float roughness = 0.6f);

/// A UV sphere part (smooth normals) with `rings` x `segments` quads.
face::MeshPart sphere(glm::vec3 centre, float radius, int rings, int segments, int material);

/// An axis-aligned box part (flat normals, outward).
face::MeshPart box(glm::vec3 min, glm::vec3 max, int material);

/// A one-part, one-material sphere head (light skin tone).
face::HeadMesh sphereMesh(glm::vec3 centre = glm::vec3(0.0f), float radius = 1.0f, int rings = 32,
                          int segments = 48);

/// A "mouth" test object: a front plate at z = 0 spanning [-1,1]^2 with a
/// square hole of half-size `holeHalf` at the centre (skin material), behind
/// it a cavity box of depth 1 lined with a near-black material.
face::HeadMesh plateWithCavity(float holeHalf = 0.3f);

/// Sum of triangles over parts (mesh.h's own count lives in fala_face).
size_t triangles(const face::HeadMesh& mesh);

}  // namespace fala::render::test
