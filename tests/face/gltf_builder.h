// Test helper: writes small glTF files (.gltf with an external .bin, or .glb)
// from arrays, so loader tests can build valid and deliberately broken heads.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fala::test {

class GltfBuilder {
 public:
  nlohmann::json doc = {{"asset", {{"version", "2.0"}}},          {"buffers", nlohmann::json::array()},
                        {"bufferViews", nlohmann::json::array()}, {"accessors", nlohmann::json::array()},
                        {"meshes", nlohmann::json::array()},      {"nodes", nlohmann::json::array()},
                        {"scenes", nlohmann::json::array()}};
  std::vector<uint8_t> bin;

  /// Appends raw bytes as a bufferView; returns its index.
  int view(const void* data, size_t bytes) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t offset = bin.size();
    bin.resize(offset + bytes);
    std::memcpy(bin.data() + offset, data, bytes);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  template <class T>
  int accessor(const std::vector<T>& values, int componentType, const std::string& type, size_t count,
               bool normalized = false) {
    const int v = view(values.data(), values.size() * sizeof(T));
    nlohmann::json a = {
        {"bufferView", v}, {"componentType", componentType}, {"count", count}, {"type", type}};
    if (normalized) a["normalized"] = true;
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  int positions(const std::vector<float>& xyz) {
    const int a = accessor(xyz, 5126, "VEC3", xyz.size() / 3);
    std::vector<double> lo(3, 1e30), hi(3, -1e30);
    for (size_t i = 0; i < xyz.size(); ++i)
      lo[i % 3] = std::min(lo[i % 3], double(xyz[i])), hi[i % 3] = std::max(hi[i % 3], double(xyz[i]));
    doc["accessors"][a]["min"] = lo;
    doc["accessors"][a]["max"] = hi;
    return a;
  }
  int mesh(const std::string& name, const nlohmann::json& primitives) {
    doc["meshes"].push_back({{"name", name}, {"primitives", primitives}});
    return static_cast<int>(doc["meshes"].size()) - 1;
  }
  int node(nlohmann::json n) {
    doc["nodes"].push_back(std::move(n));
    return static_cast<int>(doc["nodes"].size()) - 1;
  }
  void scene(const std::vector<int>& roots) {
    doc["scenes"].push_back({{"nodes", roots}});
    doc["scene"] = 0;
  }

  /// .gltf + "<stem>.bin" beside it.
  void writeGltf(const std::filesystem::path& path) {
    const std::string binName = path.stem().string() + ".bin";
    doc["buffers"] = nlohmann::json::array({{{"uri", binName}, {"byteLength", bin.size()}}});
    std::ofstream(path.parent_path() / binName, std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), bin.size());
    std::ofstream(path) << doc.dump(1);
  }
  /// Binary .glb: header, JSON chunk, BIN chunk.
  std::string glbBytes() {
    while (bin.size() % 4) bin.push_back(0);
    doc["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
    std::string json = doc.dump();
    while (json.size() % 4) json.push_back(' ');
    std::string out;
    auto u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    out += "glTF";
    u32(2);
    u32(static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    u32(static_cast<uint32_t>(json.size()));
    u32(0x4E4F534A);
    out += json;
    u32(static_cast<uint32_t>(bin.size()));
    u32(0x004E4942);
    out.append(reinterpret_cast<const char*>(bin.data()), bin.size());
    return out;
  }
  void writeGlb(const std::filesystem::path& path) {
    const std::string bytes = glbBytes();
    std::ofstream(path, std::ios::binary).write(bytes.data(), bytes.size());
  }
};

}  // namespace fala::test
