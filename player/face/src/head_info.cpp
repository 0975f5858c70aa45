// describeHead(): the text of `fala head info <file>`.
#include <cstdio>
#include <limits>
#include <sstream>

#include <glm/common.hpp>

#include "fala/core/error.h"
#include "fala/face/arkit_rig.h"
#include "fala/face/face_rig.h"
#include "fala/face/landmarks_io.h"

namespace fala::face {
namespace {

std::string fmt(const glm::dvec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
  return buf;
}

const char* roleName(JawRole r) {
  return r == JawRole::Jaw ? "jaw" : r == JawRole::Rigid ? "rigid" : "skin";
}

}  // namespace

std::string describeHead(const std::filesystem::path& file,
                         const std::optional<std::filesystem::path>& landmarksFile) {
  std::ostringstream out;
  const GltfHead gltf = loadGltf(file);
  const HeadMesh& mesh = gltf.mesh;
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const MeshPart& part : mesh.parts)
    for (const auto& p : part.positions) lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
  out << "head: " << file.string() << "\n"
      << "parts: " << mesh.parts.size() << ", vertices: " << mesh.vertexCount()
      << ", triangles: " << mesh.triangleCount() << "\n"
      << "bounds (head units): " << fmt(lo) << " .. " << fmt(hi) << "\n";
  for (size_t i = 0; i < mesh.parts.size(); ++i) {
    const MeshPart& part = mesh.parts[i];
    size_t tris = 0;
    for (const auto& prim : part.primitives) tris += prim.indices.size() / 3;
    out << "  part " << i << " '" << part.name << "': " << part.positions.size() << " vertices, " << tris
        << " triangles, " << part.primitives.size() << " primitive(s)" << (part.uvs.empty() ? "" : ", uv")
        << (part.colors.empty() ? "" : ", colour") << "\n";
  }
  out << "materials: " << mesh.materials.size() << ", textures: " << mesh.textures.size() << "\n";
  const ArkitBinding arkit = findArkitShapes(mesh);
  if (arkit.part >= 0)
    out << "ARKit blendshapes: " << (kArkitShapeCount - static_cast<int>(arkit.missing.size())) << " of "
        << kArkitShapeCount << " on part '" << mesh.parts[static_cast<size_t>(arkit.part)].name << "'"
        << (arkit.complete() ? " (driven by the ARKit rig, docs/arkit.md)" : "") << "\n";
  if (const std::string credit = headCredit(file); !credit.empty()) out << "credit: " << credit << "\n";
  for (const auto& w : gltf.warnings) out << "warning: " << w << "\n";
  try {
    const LoadedHead head = loadHead(file, landmarksFile);
    const Landmarks& lm = head.landmarks;
    out << "landmarks: " << head.landmarksSource << "\n"
        << "  p1 " << fmt(lm.p1.position) << "  p2 " << fmt(lm.p2.position) << "  p2_mirror "
        << fmt(lm.p2Mirror.position) << "\n  p3 " << fmt(lm.p3.position) << "  p4 " << fmt(lm.p4.position)
        << "\n  tmj_centre " << fmt(lm.tmjCentre) << "  tmj_axis " << fmt(lm.tmjAxis) << "\n"
        << "  units_per_mm " << lm.unitsPerMm << "\n";
    for (size_t i = 0; i < head.mesh.parts.size(); ++i)
      if (head.mesh.parts[i].role != JawRole::Skin)
        out << "  part '" << head.mesh.parts[i].name << "' is " << roleName(head.mesh.parts[i].role) << "\n";
    const FaceRig rig(head.mesh, lm, RigOptions{3.0, head.landmarksSource});
    const double u = rig.unitsPerMm();
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "rig (mm): r4 %.2f, theta4(t0) %.2f deg, a %.2f, b1 %.2f, b3 %.2f, F1 %.3f, F3 %.3f\n",
                  rig.tmj().r4() / u, rig.tmj().theta0_rad() * 180.0 / 3.14159265358979, rig.upperLip().a / u,
                  rig.upperLip().b / u, rig.lowerLip().b / u, rig.upperLip().f, rig.lowerLip().f);
    out << buf;
  } catch (const InputError& e) {
    out << "landmarks: not usable: " << e.what() << "\n";
  }
  return out.str();
}

}  // namespace fala::face
