// Reading and writing a head's landmarks in fala's JSON format (docs/face.md
// "Landmarks"): from a glTF's `extras.fala_landmarks` or a sidecar file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fala/core/error.h"
#include "fala/face/gltf_loader.h"
#include "fala/face/landmarks.h"
#include "fala/face/mesh.h"

namespace fala::face {

/// Adult mouth width (cheilion–cheilion) used to derive units_per_mm when a
/// head does not give it: 50 mm. Farkas (1994), "Anthropometry of the Head and
/// Face", reports ch–ch of about 50 mm in young adult women and 54–55 mm in
/// men (North American Caucasians); 50 mm is the brief's reference value.
inline constexpr double kReferenceMouthWidth_mm = 50.0;

/// Parses landmarks JSON text against a loaded head. `origins` (may be empty)
/// gives glTF mesh and node names for "mesh" references; `defaultPart` is the
/// part used when a vertex reference has no "mesh" (-1: none). Roles of the
/// parts named in jaw_meshes / rigid_meshes are set in `mesh`. Throws
/// InputError at `where` (key = the landmark) for malformed entries, and ONE
/// InputError naming every missing required landmark.
Landmarks parseLandmarks(std::string_view json, HeadMesh& mesh, const std::vector<PartOrigin>& origins,
                         const SourceLocation& where, int defaultPart = -1);

/// The sidecar files looked for beside a head file, in order of preference:
/// "<file>.landmarks.json" (head.glb.landmarks.json), then "<stem>.landmarks.json"
/// (head.landmarks.json).
std::vector<std::filesystem::path> sidecarCandidates(const std::filesystem::path& headFile);

/// Landmarks JSON (the documented format) for a head: points that name a part
/// and vertex are written as {"mesh", "vertex"}, free points as [x, y, z].
std::string landmarksToJson(const Landmarks& landmarks, const HeadMesh& mesh);

/// A head ready for the rig.
struct LoadedHead {
  HeadMesh mesh;
  Landmarks landmarks;
  std::string landmarksSource;  ///< the sidecar path, or "extras of <where>"
  std::vector<std::string> warnings;
};

/// Loads a glTF head and its landmarks. Landmarks come from, in order: the
/// explicit `landmarksFile`, a sidecar (sidecarCandidates), the glTF extras
/// (`fala_landmarks` in the scene, then node, then mesh extras).
LoadedHead loadHead(const std::filesystem::path& file,
                    const std::optional<std::filesystem::path>& landmarksFile = std::nullopt);

/// A human-readable summary of a head for `fala head info`: parts, counts,
/// bounds, materials, textures, landmarks and derived rig quantities.
std::string describeHead(const std::filesystem::path& file,
                         const std::optional<std::filesystem::path>& landmarksFile = std::nullopt);

}  // namespace fala::face
