// Loading a glTF 2.0 head (.gltf or .glb) into a HeadMesh with tinygltf.
//
// Every node of every scene that carries a mesh becomes one MeshPart (a mesh
// instanced by two nodes gives two parts), with the node's world transform
// baked into positions and normals. A part's vertices are its primitives'
// vertices concatenated in primitive order, each primitive contributing all
// `count` vertices of its POSITION accessor, so vertex i of a one-primitive
// mesh is glTF vertex i. Morph targets (POSITION and NORMAL offsets, names
// from the mesh's extras.targetNames) are read into MeshPart::morphTargets;
// skins, animations and cameras are ignored (docs/face.md).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fala/face/mesh.h"

namespace fala::face {

/// Where a MeshPart came from in the glTF file; used to resolve landmark
/// references by name ("mesh": "<part, mesh or node name>").
struct PartOrigin {
  int node = -1;                 ///< glTF node index
  int mesh = -1;                 ///< glTF mesh index
  std::string nodeName;          ///< may be empty
  std::string meshName;          ///< may be empty
  std::vector<int> firstVertex;  ///< per glTF primitive: its first vertex in the part (-1 = skipped)
};

struct GltfHead {
  HeadMesh mesh;
  std::vector<PartOrigin> origins;  ///< one per mesh.parts
  /// The raw `extras` of the file as one JSON object:
  /// {"scenes": [..], "nodes": [..], "meshes": [..]}, indexed like the glTF
  /// arrays, null where an object has no extras.
  std::string extrasJson;
  std::vector<std::string> warnings;  ///< skipped primitives, tinygltf warnings
};

/// Loads a .gltf or .glb (detected by the "glTF" magic, not the extension).
/// Throws fala::InputError naming the file and the problem for anything that
/// is not a loadable glTF head: not glTF, truncated, bad accessors or buffer
/// views, indices out of range, missing buffers or images, no triangles.
GltfHead loadGltf(const std::filesystem::path& file);

/// loadGltf() of a file's bytes already in memory; `name` is used in messages
/// and relative buffer and image URIs resolve against `baseDirectory`.
GltfHead loadGltfFromMemory(std::string_view bytes, const std::string& name,
                            const std::filesystem::path& baseDirectory);

}  // namespace fala::face
