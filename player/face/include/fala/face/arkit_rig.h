// ARKit-rigged heads (docs/arkit.md): a glTF head whose skin carries the 52
// blendshapes of Apple's ARFaceAnchor.BlendShapeLocation as morph targets is
// driven from the model's fiducial trajectories by solving, per frame, the
// bounded (0..1) weights of its jaw and mouth blendshapes that reproduce P1,
// P2, P2', P3 and P4 on the head's landmark vertices (least squares with a
// small smoothness term toward the previous frame's weights).
//
// Frames and units: like FaceRig, the head's own units and frame; postures in
// mm of the head frame (DESIGN.md), scaled by Landmarks::unitsPerMm. Errors
// are reported in mm (model units / unitsPerMm).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fala/face/face_rig.h"
#include "fala/face/landmarks.h"
#include "fala/face/mesh.h"
#include "fala/visemes/viseme.h"

namespace fala::face {

inline constexpr int kArkitShapeCount = 52;

/// Apple's names (BlendShapeLocation raw values, e.g. "eyeBlink_L", "jawOpen"),
/// in the order of Live Link Face's blendshape indices 0..51.
const std::array<std::string_view, kArkitShapeCount>& arkitShapeNames();

/// The shape's name as Live Link Face spells it ("EyeBlinkLeft", "JawOpen").
std::string liveLinkShapeName(int shape);

/// Index 0..51 of an ARKit shape name in any of the spellings in use: Apple's
/// raw value ("mouthSmile_L"), the Swift case ("mouthSmileLeft") or Live Link
/// Face's ("MouthSmileLeft"); case-insensitive. -1 for anything else.
int arkitShapeIndex(std::string_view name);

/// The columns of Live Link Face's CSV after "Timecode,BlendShapeCount": the
/// 52 shapes (in the CSV's own order, which swaps some left/right pairs
/// against the index order) then HeadYaw, HeadPitch, HeadRoll, LeftEyeYaw,
/// LeftEyePitch, LeftEyeRoll, RightEyeYaw, RightEyePitch, RightEyeRoll.
const std::array<std::string_view, 61>& liveLinkCsvColumns();

/// Where a head's ARKit shapes are: the part whose morph targets match the
/// most ARKit names, and per shape its target index there (-1 when absent).
struct ArkitBinding {
  int part = -1;
  std::array<int, kArkitShapeCount> target{};
  std::vector<std::string> missing;  ///< Apple names with no target
  bool complete() const { return part >= 0 && missing.empty(); }
};
ArkitBinding findArkitShapes(const HeadMesh& mesh);
/// True when a part of the head carries all 52 ARKit blendshapes.
bool hasArkitShapes(const HeadMesh& mesh);

/// The credit a third-party head asks for wherever it is shown, by file name:
/// "model by Face Cap" for facecap.glb (../shared/heads/PROVENANCE.md); "" otherwise.
std::string headCredit(const std::filesystem::path& headFile);

using ArkitWeights = std::array<double, kArkitShapeCount>;

struct ArkitRigOptions {
  RigOptions rig;  ///< for the fiducial targets (lip contact, rest lip gap) and the TMJ
  /// λ of the solve, per unit weight², against residuals in mm²: a weight
  /// change of 1 costs as much as 0.1 mm of error at every fiducial coordinate.
  double smoothness = 0.01;
  double ridge = 1e-4;  ///< μ: keeps the solve unique when shapes are redundant
};

/// One frame's solution and how well it reproduces the fiducials.
struct ArkitSolve {
  ArkitWeights weights{};                            ///< solved shapes; others 0
  std::array<double, kRigFiducialCount> error_mm{};  ///< |achieved − target| per fiducial
  double rms_mm = 0;                                 ///< over the 5 fiducials
  double max_mm = 0;
};

class ArkitRig {
 public:
  /// Throws InputError (options.rig.sourceName) when the head lacks ARKit
  /// shapes or the landmarks do not make a rig (FaceRig's checks), or when a
  /// fiducial is not a vertex of the ARKit part.
  ArkitRig(const HeadMesh& rest, const Landmarks& landmarks, ArkitRigOptions options = {});

  /// The weights for a posture (mm from rest); `previous` (may be null) is the
  /// previous frame's, toward which the smoothness term pulls.
  ArkitSolve solve(const visemes::Posture& posture, const ArkitWeights* previous = nullptr) const;

  /// The head in these weights: the ARKit part's rest positions plus the
  /// weighted offsets (normals likewise, or recomputed when the targets have
  /// none); jaw parts (jaw_meshes) follow the TMJ pose of `posture`. Other
  /// parts are the rest's. `out` is resized on first use.
  void apply(const ArkitWeights& weights, const visemes::Posture& posture, HeadMesh& out) const;

  /// The shapes the solve uses (jaw and mouth; tongueOut and shapes whose
  /// targets do not move any fiducial are left out), as indices 0..51.
  const std::vector<int>& solvedShapes() const { return solved_; }
  const ArkitBinding& binding() const { return binding_; }
  const FaceRig& faceRig() const { return rig_; }
  const HeadMesh& rest() const { return rig_.rest(); }

 private:
  FaceRig rig_;
  ArkitRigOptions options_;
  ArkitBinding binding_;
  std::vector<int> solved_;
  std::vector<double> a_;  ///< 15 × solved_.size(), fiducial offsets in mm (model axes)
  bool targetNormals_ = false;
};

}  // namespace fala::face
