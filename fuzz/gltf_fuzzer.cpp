// libFuzzer target for glTF head loading from memory (.gltf JSON and .glb,
// through tinygltf compiled into the fuzzer, then fala's accessors, node
// transforms, triangulation and materials). Relative URIs resolve against an
// empty folder. A fala::Error is the expected outcome for bad input; anything
// else (a crash, a sanitizer report, another exception) is a bug. An accepted
// head must keep what gltf_loader.h promises: triangles on existing vertices.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "fala/core/error.h"
#include "fala/face/gltf_loader.h"

namespace {

void check(const fala::face::GltfHead& head) {
  if (head.origins.size() != head.mesh.parts.size()) __builtin_trap();
  for (const auto& part : head.mesh.parts) {
    if (part.normals.size() != part.positions.size()) __builtin_trap();
    if (!part.uvs.empty() && part.uvs.size() != part.positions.size()) __builtin_trap();
    if (!part.colors.empty() && part.colors.size() != part.positions.size()) __builtin_trap();
    for (const auto& p : part.primitives) {
      if (p.indices.size() % 3 != 0) __builtin_trap();
      if (p.material < 0 || p.material >= static_cast<int>(head.mesh.materials.size())) __builtin_trap();
      for (uint32_t i : p.indices)
        if (i >= part.positions.size()) __builtin_trap();
    }
  }
  for (const auto& m : head.mesh.materials)
    if (m.texture >= static_cast<int>(head.mesh.textures.size())) __builtin_trap();
  for (const auto& t : head.mesh.textures)
    if (t.rgba.size() != static_cast<size_t>(t.width) * static_cast<size_t>(t.height) * 4) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path empty = [] {
    const auto dir = std::filesystem::temp_directory_path() / "fala-gltf-fuzzer-empty";
    std::filesystem::create_directories(dir);
    return dir;
  }();
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    check(fala::face::loadGltfFromMemory(bytes, "fuzz.gltf", empty));
  } catch (const fala::Error&) {
  }
  return 0;
}
