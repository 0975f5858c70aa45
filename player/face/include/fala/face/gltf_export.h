// Writing a head (HeadMesh + Landmarks) as glTF 2.0 with tinygltf: `.glb`
// (binary) or `.gltf` (JSON with embedded base64 buffers), chosen by the
// file's extension or explicitly. docs/default-head.md "Export".
//
// Layout: one glTF node and mesh per part, named after the part (node extras
// {"fala_role": "skin" | "jaw" | "rigid"}); one glTF primitive per part
// primitive with POSITION, NORMAL, COLOR_0 (vertex colours, when present),
// TEXCOORD_0 (when present) and uint32 indices; materials as
// pbrMetallicRoughness (baseColorFactor, roughnessFactor, metallic 0,
// baseColorTexture for textured ones); textures embedded as PNG. The
// landmarks go in the scene's `extras.fala_landmarks` in the format of
// docs/face.md, so the file loads back through fala::face::loadHead.
// Coordinates are written as they are (no unit conversion, no node transform).
#pragma once

#include <filesystem>

#include "fala/face/landmarks.h"
#include "fala/face/mesh.h"

namespace fala::face {

enum class GltfFormat {
  ByExtension,  ///< ".glb" → Binary, ".gltf" → Embedded; anything else is an InputError
  Binary,       ///< .glb container
  Embedded,     ///< .gltf JSON, buffers and images as data URIs
};

/// Writes the head atomically (temporary sibling, renamed when complete).
/// When a primitive uses only part of its part's vertices, or primitives share
/// vertices, each glTF primitive gets its own vertex arrays; landmark vertex
/// indices are remapped to the vertex numbering a reader gets by concatenating
/// a mesh's primitives in order (the rule of docs/face.md). Throws InputError
/// for an unknown extension or a malformed mesh (index out of range, array
/// sizes that disagree), SystemError when the file cannot be written.
void writeGltf(const HeadMesh& mesh, const Landmarks& landmarks, const std::filesystem::path& path,
               GltfFormat format = GltfFormat::ByExtension);

}  // namespace fala::face
