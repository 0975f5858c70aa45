#include "fala/face/landmarks_io.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "fala/core/files.h"

namespace fala::face {
namespace {

using Json = nlohmann::json;

// Keys of the format (docs/face.md). Required ones are reported together.
constexpr const char* kPointKeys[] = {"p1", "p2", "p2_mirror", "p3", "p4"};
constexpr const char* kPositionKeys[] = {"tmj_centre", "f1", "f3", "neck"};

class Parser {
 public:
  Parser(HeadMesh& mesh, const std::vector<PartOrigin>& origins, SourceLocation where, int defaultPart)
      : mesh_(mesh), origins_(origins), where_(std::move(where)), defaultPart_(defaultPart) {}

  Landmarks parse(const Json& j) {
    if (!j.is_object()) error("", "expected a JSON object of landmarks");
    std::vector<std::string> missing;
    for (const char* k : kPointKeys)
      if (!j.contains(k)) missing.push_back(k);
    for (const char* k : kPositionKeys)
      if (!j.contains(k)) missing.push_back(k);
    if (!missing.empty()) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      error("", "missing landmark" + std::string(missing.size() > 1 ? "s " : " ") + list +
                    " (required: p1, p2, p2_mirror, p3, p4, tmj_centre, f1, f3, neck; see docs/face.md)");
    }
    Landmarks lm;
    lm.p1 = point(j, "p1");
    lm.p2 = point(j, "p2");
    lm.p2Mirror = point(j, "p2_mirror");
    lm.p3 = point(j, "p3");
    lm.p4 = point(j, "p4");
    lm.tmjCentre = position(j, "tmj_centre");
    lm.f1 = position(j, "f1");
    lm.f3 = position(j, "f3");
    lm.neck = position(j, "neck");
    // Lengths in double: a float difference or length may overflow to
    // infinity (a NaN axis and an infinite scale; trapped by fuzz/landmarks_fuzzer's checks).
    const glm::dvec3 corners = glm::dvec3(lm.p2.position) - glm::dvec3(lm.p2Mirror.position);
    const double mouthWidth = glm::length(corners);
    if (!(mouthWidth > 0.0)) error("p2", "the mouth corners p2 and p2_mirror coincide");
    if (j.contains("tmj_axis")) {
      const glm::dvec3 axis(position(j, "tmj_axis"));
      const double length = glm::length(axis);
      if (!(length > 0.0)) error("tmj_axis", "expected a non-zero direction");
      lm.tmjAxis = glm::vec3(axis / length);
    } else {
      lm.tmjAxis = glm::vec3(corners / mouthWidth);  // lateral, as the corners' line
    }
    lm.jawParts = parts(j, "jaw_meshes", JawRole::Jaw);
    lm.rigidParts = parts(j, "rigid_meshes", JawRole::Rigid);
    if (j.contains("units_per_mm")) {
      const Json& u = j["units_per_mm"];
      const double v = u.is_number() ? u.get<double>() : 0.0;
      if (!(v > 0.0) || !(v <= std::numeric_limits<float>::max()) || !(static_cast<float>(v) > 0.0f))
        error("units_per_mm", "expected a positive number (head units per millimetre) within float range");
      lm.unitsPerMm = static_cast<float>(v);
    } else {
      lm.unitsPerMm = static_cast<float>(mouthWidth / kReferenceMouthWidth_mm);
      if (!(lm.unitsPerMm > 0.0f))
        error("p2", "the mouth corners p2 and p2_mirror are too close to give the head's scale");
    }
    return lm;
  }

 private:
  [[noreturn]] void error(const std::string& key, const std::string& what) const {
    SourceLocation at = where_;
    at.key = at.key.empty() ? key : (key.empty() ? at.key : at.key + "." + key);
    throw InputError(at, what);
  }

  glm::vec3 position(const Json& j, const char* key) const {
    const Json& v = j[key];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      error(key, "expected [x, y, z] (head units, after node transforms)");
    const glm::vec3 p(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      error(key, "coordinates must be finite");
    return p;
  }

  LandmarkPoint point(const Json& j, const char* key) const {
    const Json& v = j[key];
    LandmarkPoint lp;
    if (v.is_array()) {
      lp.position = position(j, key);
      return lp;
    }
    if (!v.is_object() || !v.contains("vertex") || !v["vertex"].is_number_integer())
      error(key, "expected [x, y, z] or {\"mesh\": \"<name>\", \"vertex\": <index>}");
    if (v.contains("mesh")) {
      if (!v["mesh"].is_string()) error(key, "\"mesh\" must be a string");
      lp.part = findPart(v["mesh"].get<std::string>(), key);
    } else if (defaultPart_ >= 0) {
      lp.part = defaultPart_;
    } else if (mesh_.parts.size() == 1) {
      lp.part = 0;
    } else {
      error(key, "a vertex reference needs \"mesh\" when the head has several meshes");
    }
    const int64_t vertex = v["vertex"].get<int64_t>();
    const auto& positions = mesh_.parts[lp.part].positions;
    if (vertex < 0 || vertex >= static_cast<int64_t>(positions.size()))
      error(key, "vertex " + std::to_string(vertex) + " is out of range: mesh '" + mesh_.parts[lp.part].name +
                     "' has " + std::to_string(positions.size()) + " vertices");
    lp.vertex = static_cast<int>(vertex);
    lp.position = positions[lp.vertex];
    return lp;
  }

  // A name matches a part's own name first, then its glTF mesh name, then its
  // node name; several parts matching the same way is an error.
  int findPart(const std::string& name, const std::string& key) const {
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<int> hits;
      for (size_t i = 0; i < mesh_.parts.size(); ++i) {
        const bool hasOrigin = i < origins_.size();
        const std::string& candidate = pass == 0    ? mesh_.parts[i].name
                                       : !hasOrigin ? std::string()
                                       : pass == 1  ? origins_[i].meshName
                                                    : origins_[i].nodeName;
        if (!candidate.empty() && candidate == name) hits.push_back(static_cast<int>(i));
      }
      if (hits.size() == 1) return hits[0];
      if (hits.size() > 1)
        error(key, "mesh name '" + name + "' is ambiguous (" + std::to_string(hits.size()) + " parts)");
    }
    std::string known;
    for (const auto& p : mesh_.parts) known += (known.empty() ? "" : ", ") + p.name;
    error(key, "no mesh named '" + name + "' (parts: " + known + ")");
  }

  std::vector<int> parts(const Json& j, const char* key, JawRole role) const {
    std::vector<int> out;
    if (!j.contains(key)) return out;
    const Json& v = j[key];
    if (!v.is_array()) error(key, "expected an array of mesh names");
    for (const Json& n : v) {
      if (!n.is_string()) error(key, "expected an array of mesh names");
      const int part = findPart(n.get<std::string>(), key);
      mesh_.parts[part].role = role;
      out.push_back(part);
    }
    return out;
  }

  HeadMesh& mesh_;
  const std::vector<PartOrigin>& origins_;
  SourceLocation where_;
  int defaultPart_;
};

Json pointJson(const LandmarkPoint& p, const HeadMesh& mesh) {
  if (p.part >= 0 && p.part < static_cast<int>(mesh.parts.size()) && p.vertex >= 0)
    return {{"mesh", mesh.parts[p.part].name}, {"vertex", p.vertex}};
  return {p.position.x, p.position.y, p.position.z};
}

Json vecJson(const glm::vec3& v) {
  return {v.x, v.y, v.z};
}

// The first `fala_landmarks` in the extras: scenes, then nodes, then meshes.
struct ExtrasHit {
  Json landmarks;
  std::string where;
  int defaultPart = -1;
};

std::optional<ExtrasHit> findInExtras(const GltfHead& head) {
  const Json extras = Json::parse(head.extrasJson, nullptr, false);
  if (extras.is_discarded()) return std::nullopt;
  for (const char* level : {"scenes", "nodes", "meshes"}) {
    if (!extras.contains(level)) continue;
    const Json& array = extras[level];
    for (size_t i = 0; i < array.size(); ++i) {
      if (!array[i].is_object() || !array[i].contains("fala_landmarks")) continue;
      ExtrasHit hit{array[i]["fala_landmarks"],
                    std::string(level) + "[" + std::to_string(i) + "].extras.fala_landmarks"};
      // A vertex reference without "mesh" in a mesh's (or node's) extras means that mesh.
      for (size_t p = 0; p < head.origins.size(); ++p) {
        const bool mine = (std::string(level) == "meshes" && head.origins[p].mesh == static_cast<int>(i)) ||
                          (std::string(level) == "nodes" && head.origins[p].node == static_cast<int>(i));
        if (mine) {
          hit.defaultPart = static_cast<int>(p);
          break;
        }
      }
      return hit;
    }
  }
  return std::nullopt;
}

}  // namespace

Landmarks parseLandmarks(std::string_view json, HeadMesh& mesh, const std::vector<PartOrigin>& origins,
                         const SourceLocation& where, int defaultPart) {
  const Json j = Json::parse(json, nullptr, false);
  if (j.is_discarded()) throw InputError(where, "landmarks are not valid JSON");
  return Parser(mesh, origins, where, defaultPart).parse(j);
}

std::vector<std::filesystem::path> sidecarCandidates(const std::filesystem::path& headFile) {
  std::filesystem::path full = headFile;
  full += ".landmarks.json";
  std::filesystem::path stem = headFile;
  stem.replace_extension(".landmarks.json");
  return {full, stem};
}

std::string landmarksToJson(const Landmarks& lm, const HeadMesh& mesh) {
  Json j;
  j["p1"] = pointJson(lm.p1, mesh);
  j["p2"] = pointJson(lm.p2, mesh);
  j["p2_mirror"] = pointJson(lm.p2Mirror, mesh);
  j["p3"] = pointJson(lm.p3, mesh);
  j["p4"] = pointJson(lm.p4, mesh);
  j["tmj_centre"] = vecJson(lm.tmjCentre);
  j["tmj_axis"] = vecJson(lm.tmjAxis);
  j["f1"] = vecJson(lm.f1);
  j["f3"] = vecJson(lm.f3);
  j["neck"] = vecJson(lm.neck);
  Json jaw = Json::array(), rigid = Json::array();
  for (int p : lm.jawParts) jaw.push_back(mesh.parts.at(p).name);
  for (int p : lm.rigidParts) rigid.push_back(mesh.parts.at(p).name);
  j["jaw_meshes"] = jaw;
  j["rigid_meshes"] = rigid;
  j["units_per_mm"] = lm.unitsPerMm;
  return j.dump(2);
}

LoadedHead loadHead(const std::filesystem::path& file,
                    const std::optional<std::filesystem::path>& landmarksFile) {
  GltfHead gltf = loadGltf(file);
  LoadedHead out;
  out.warnings = gltf.warnings;
  std::optional<std::filesystem::path> sidecar = landmarksFile;
  if (!sidecar) {
    for (const auto& candidate : sidecarCandidates(file)) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(candidate, ec)) {
        sidecar = candidate;
        break;
      }
    }
  }
  if (sidecar) {
    const std::string text = readFile(*sidecar);
    out.landmarks = parseLandmarks(text, gltf.mesh, gltf.origins, {sidecar->string(), 0, ""});
    out.landmarksSource = sidecar->string();
  } else if (auto hit = findInExtras(gltf)) {
    out.landmarks = parseLandmarks(hit->landmarks.dump(), gltf.mesh, gltf.origins,
                                   {file.string(), 0, hit->where}, hit->defaultPart);
    out.landmarksSource = "extras " + hit->where;
  } else {
    const auto names = sidecarCandidates(file);
    throw InputError(
        {file.string(), 0, ""},
        "no landmarks: missing p1, p2, p2_mirror, p3, p4, tmj_centre, f1, f3, neck — the head has no "
        "extras.fala_landmarks and there is no sidecar " +
            names[0].filename().string() + " or " + names[1].filename().string() + " (docs/face.md)");
  }
  out.mesh = std::move(gltf.mesh);
  return out;
}

}  // namespace fala::face
