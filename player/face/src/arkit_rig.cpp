// ARKit shape names, the binding of a head's morph targets to them, and the
// per-frame solve of arkit_rig.h (docs/arkit.md).
#include "fala/face/arkit_rig.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <glm/geometric.hpp>

#include "fala/core/error.h"
#include "fala/face/blendshape_solver.h"

namespace fala::face {
namespace {

// Apple's BlendShapeLocation raw values in Live Link Face's index order.
constexpr std::array<std::string_view, kArkitShapeCount> kNames = {
    "eyeBlink_L",     "eyeLookDown_L",  "eyeLookIn_L",      "eyeLookOut_L",     "eyeLookUp_L",
    "eyeSquint_L",    "eyeWide_L",      "eyeBlink_R",       "eyeLookDown_R",    "eyeLookIn_R",
    "eyeLookOut_R",   "eyeLookUp_R",    "eyeSquint_R",      "eyeWide_R",        "jawForward",
    "jawLeft",        "jawRight",       "jawOpen",          "mouthClose",       "mouthFunnel",
    "mouthPucker",    "mouthLeft",      "mouthRight",       "mouthSmile_L",     "mouthSmile_R",
    "mouthFrown_L",   "mouthFrown_R",   "mouthDimple_L",    "mouthDimple_R",    "mouthStretch_L",
    "mouthStretch_R", "mouthRollLower", "mouthRollUpper",   "mouthShrugLower",  "mouthShrugUpper",
    "mouthPress_L",   "mouthPress_R",   "mouthLowerDown_L", "mouthLowerDown_R", "mouthUpperUp_L",
    "mouthUpperUp_R", "browDown_L",     "browDown_R",       "browInnerUp",      "browOuterUp_L",
    "browOuterUp_R",  "cheekPuff",      "cheekSquint_L",    "cheekSquint_R",    "noseSneer_L",
    "noseSneer_R",    "tongueOut"};

// Live Link Face's CSV columns after Timecode and BlendShapeCount. Its order
// differs from the index order at JawRight/JawLeft and MouthRight/MouthLeft.
constexpr std::array<std::string_view, 61> kCsvColumns = {"EyeBlinkLeft",
                                                          "EyeLookDownLeft",
                                                          "EyeLookInLeft",
                                                          "EyeLookOutLeft",
                                                          "EyeLookUpLeft",
                                                          "EyeSquintLeft",
                                                          "EyeWideLeft",
                                                          "EyeBlinkRight",
                                                          "EyeLookDownRight",
                                                          "EyeLookInRight",
                                                          "EyeLookOutRight",
                                                          "EyeLookUpRight",
                                                          "EyeSquintRight",
                                                          "EyeWideRight",
                                                          "JawForward",
                                                          "JawRight",
                                                          "JawLeft",
                                                          "JawOpen",
                                                          "MouthClose",
                                                          "MouthFunnel",
                                                          "MouthPucker",
                                                          "MouthRight",
                                                          "MouthLeft",
                                                          "MouthSmileLeft",
                                                          "MouthSmileRight",
                                                          "MouthFrownLeft",
                                                          "MouthFrownRight",
                                                          "MouthDimpleLeft",
                                                          "MouthDimpleRight",
                                                          "MouthStretchLeft",
                                                          "MouthStretchRight",
                                                          "MouthRollLower",
                                                          "MouthRollUpper",
                                                          "MouthShrugLower",
                                                          "MouthShrugUpper",
                                                          "MouthPressLeft",
                                                          "MouthPressRight",
                                                          "MouthLowerDownLeft",
                                                          "MouthLowerDownRight",
                                                          "MouthUpperUpLeft",
                                                          "MouthUpperUpRight",
                                                          "BrowDownLeft",
                                                          "BrowDownRight",
                                                          "BrowInnerUp",
                                                          "BrowOuterUpLeft",
                                                          "BrowOuterUpRight",
                                                          "CheekPuff",
                                                          "CheekSquintLeft",
                                                          "CheekSquintRight",
                                                          "NoseSneerLeft",
                                                          "NoseSneerRight",
                                                          "TongueOut",
                                                          "HeadYaw",
                                                          "HeadPitch",
                                                          "HeadRoll",
                                                          "LeftEyeYaw",
                                                          "LeftEyePitch",
                                                          "LeftEyeRoll",
                                                          "RightEyeYaw",
                                                          "RightEyePitch",
                                                          "RightEyeRoll"};

// One spelling for all: lower case, no '_', a trailing "left"/"right" as "l"/"r".
std::string normalise(std::string_view name) {
  std::string s;
  for (char c : name)
    if (c != '_') s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  auto endsWith = [&](std::string_view suffix) {
    return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (endsWith("left"))
    s.replace(s.size() - 4, 4, "l");
  else if (endsWith("right"))
    s.replace(s.size() - 5, 5, "r");
  return s;
}

// Jaw and mouth shapes: the ones that move the lips and chin (indices 14..40).
bool isSpeechShape(int i) {
  return i >= 14 && i <= 40;
}

}  // namespace

const std::array<std::string_view, kArkitShapeCount>& arkitShapeNames() {
  return kNames;
}
const std::array<std::string_view, 61>& liveLinkCsvColumns() {
  return kCsvColumns;
}

std::string liveLinkShapeName(int shape) {
  std::string s(kNames.at(static_cast<size_t>(shape)));
  s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  if (s.ends_with("_L")) s.replace(s.size() - 2, 2, "Left");
  if (s.ends_with("_R")) s.replace(s.size() - 2, 2, "Right");
  return s;
}

int arkitShapeIndex(std::string_view name) {
  const std::string n = normalise(name);
  for (int i = 0; i < kArkitShapeCount; ++i)
    if (normalise(kNames[static_cast<size_t>(i)]) == n) return i;
  return -1;
}

ArkitBinding findArkitShapes(const HeadMesh& mesh) {
  ArkitBinding best;
  best.target.fill(-1);
  int bestCount = 0;
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    std::array<int, kArkitShapeCount> target;
    target.fill(-1);
    int count = 0;
    const auto& targets = mesh.parts[p].morphTargets;
    for (size_t t = 0; t < targets.size(); ++t) {
      const int i = arkitShapeIndex(targets[t].name);
      if (i >= 0 && target[static_cast<size_t>(i)] < 0)
        target[static_cast<size_t>(i)] = static_cast<int>(t), ++count;
    }
    if (count > bestCount) bestCount = count, best.part = static_cast<int>(p), best.target = target;
  }
  for (int i = 0; i < kArkitShapeCount; ++i)
    if (best.target[static_cast<size_t>(i)] < 0) best.missing.emplace_back(kNames[static_cast<size_t>(i)]);
  return best;
}

std::string headCredit(const std::filesystem::path& headFile) {
  std::string stem = headFile.stem().string();
  for (char& c : stem) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return stem == "facecap" ? "model by Face Cap" : "";
}

bool hasArkitShapes(const HeadMesh& mesh) {
  return findArkitShapes(mesh).complete();
}

namespace {

FaceRig makeFaceRig(const HeadMesh& rest, const Landmarks& lm, const ArkitRigOptions& o) {
  const ArkitBinding b = findArkitShapes(rest);
  if (!b.complete()) {
    std::string missing;
    for (size_t i = 0; i < b.missing.size() && i < 8; ++i) missing += (i ? ", " : "") + b.missing[i];
    if (b.missing.size() > 8) missing += ", …";
    throw InputError({o.rig.sourceName, 0, "morph targets"},
                     "not an ARKit-rigged head: no part carries all 52 ARKit blendshapes as morph targets "
                     "(missing " +
                         std::to_string(b.missing.size()) + ": " + missing + ")");
  }
  return FaceRig(rest, lm, o.rig);
}

}  // namespace

ArkitRig::ArkitRig(const HeadMesh& rest, const Landmarks& lm, ArkitRigOptions options)
    : rig_(makeFaceRig(rest, lm, options)), options_(std::move(options)), binding_(findArkitShapes(rest)) {
  const MeshPart& part = rig_.rest().parts[static_cast<size_t>(binding_.part)];
  for (int f = 0; f < kRigFiducialCount; ++f)
    if (rig_.fiducialVertex(static_cast<RigFiducial>(f)).part != binding_.part)
      throw InputError({options_.rig.sourceName, 0, "p" + std::to_string(f)},
                       "every fiducial must be a vertex of the part that carries the ARKit blendshapes ('" +
                           part.name + "')");
  // A shape enters the solve when it is a jaw or mouth shape that moves at
  // least one fiducial by more than 1 µm.
  const double upm = rig_.unitsPerMm();
  std::vector<std::array<double, 15>> columns;
  for (int i = 0; i < kArkitShapeCount; ++i) {
    if (!isSpeechShape(i)) continue;
    const MorphTarget& t = part.morphTargets[static_cast<size_t>(binding_.target[static_cast<size_t>(i)])];
    std::array<double, 15> col{};
    double largest = 0;
    for (int f = 0; f < kRigFiducialCount; ++f) {
      const glm::dvec3 d = glm::dvec3(t.positionDeltas[static_cast<size_t>(
                               rig_.fiducialVertex(static_cast<RigFiducial>(f)).vertex)]) /
                           upm;
      for (int c = 0; c < 3; ++c) col[static_cast<size_t>(3 * f + c)] = d[c];
      largest = std::max(largest, glm::length(d));
    }
    if (largest < 1e-3) continue;
    solved_.push_back(i);
    columns.push_back(col);
  }
  const size_t n = solved_.size();
  a_.assign(15 * n, 0.0);
  for (size_t j = 0; j < n; ++j)
    for (size_t r = 0; r < 15; ++r) a_[r * n + j] = columns[j][r];
  targetNormals_ = std::all_of(part.morphTargets.begin(), part.morphTargets.end(),
                               [](const MorphTarget& t) { return !t.normalDeltas.empty(); });
}

ArkitSolve ArkitRig::solve(const visemes::Posture& posture, const ArkitWeights* previous) const {
  const size_t n = solved_.size();
  const double upm = rig_.unitsPerMm();
  BoundedLsqProblem pr;
  pr.rows = 15;
  pr.cols = n;
  pr.a = a_;
  pr.b.resize(15);
  std::array<glm::dvec3, kRigFiducialCount> target{};
  for (int f = 0; f < kRigFiducialCount; ++f) {
    const auto fid = static_cast<RigFiducial>(f);
    const VertexRef v = rig_.fiducialVertex(fid);
    target[static_cast<size_t>(f)] = rig_.fiducialTarget(fid, posture);
    const glm::dvec3 d =
        (target[static_cast<size_t>(f)] -
         glm::dvec3(
             rig_.rest().parts[static_cast<size_t>(v.part)].positions[static_cast<size_t>(v.vertex)])) /
        upm;
    for (int c = 0; c < 3; ++c) pr.b[static_cast<size_t>(3 * f + c)] = d[c];
  }
  pr.smoothness = previous ? options_.smoothness : 0.0;
  pr.ridge = options_.ridge + (previous ? 0.0 : options_.smoothness);  // first frame: pulled toward rest
  if (previous) {
    pr.prior.resize(n);
    for (size_t j = 0; j < n; ++j) pr.prior[j] = (*previous)[static_cast<size_t>(solved_[j])];
  }
  const BoundedLsqResult r = solveBoundedLsq(pr, pr.prior);
  ArkitSolve out;
  for (size_t j = 0; j < n; ++j) out.weights[static_cast<size_t>(solved_[j])] = r.w[j];
  double sum2 = 0;
  for (int f = 0; f < kRigFiducialCount; ++f) {
    glm::dvec3 res(0.0);
    for (int c = 0; c < 3; ++c) {
      double s = -pr.b[static_cast<size_t>(3 * f + c)];
      for (size_t j = 0; j < n; ++j) s += a_[static_cast<size_t>(3 * f + c) * n + j] * r.w[j];
      res[c] = s;
    }
    const double e = glm::length(res);
    out.error_mm[static_cast<size_t>(f)] = e;
    out.max_mm = std::max(out.max_mm, e);
    sum2 += e * e;
  }
  out.rms_mm = std::sqrt(sum2 / kRigFiducialCount);
  return out;
}

void ArkitRig::apply(const ArkitWeights& w, const visemes::Posture& posture, HeadMesh& out) const {
  const HeadMesh& rest = rig_.rest();
  if (out.parts.size() != rest.parts.size()) out = rest;
  const auto skin = static_cast<size_t>(binding_.part);
  // Jaw parts: the mandible's rotation about the TMJ axis and translation (eq. 2–4).
  const TmjPose pose = rig_.tmjPose(posture);
  const RigFrame& fr = rig_.frame();
  const glm::dvec3 k = fr.ex;
  const double c = std::cos(pose.deltaTheta_rad), s = std::sin(pose.deltaTheta_rad);
  auto rotate = [&](const glm::dvec3& v) {  // Rodrigues about k
    return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
  };
  const glm::dvec3 shift = fr.vectorToModel(pose.translation);
  for (size_t p = 0; p < rest.parts.size(); ++p) {
    const MeshPart& src = rest.parts[p];
    MeshPart& dst = out.parts[p];
    dst.positions = src.positions;
    dst.normals = src.normals;
    if (p == skin) continue;
    if (src.role == JawRole::Jaw)
      for (size_t v = 0; v < src.positions.size(); ++v) {
        dst.positions[v] = glm::vec3(fr.origin + rotate(glm::dvec3(src.positions[v]) - fr.origin) + shift);
        dst.normals[v] = glm::vec3(rotate(glm::dvec3(src.normals[v])));
      }
  }
  const MeshPart& src = rest.parts[skin];
  MeshPart& dst = out.parts[skin];
  for (int i = 0; i < kArkitShapeCount; ++i) {
    const double wi = w[static_cast<size_t>(i)];
    if (wi == 0) continue;
    const MorphTarget& t = src.morphTargets[static_cast<size_t>(binding_.target[static_cast<size_t>(i)])];
    const auto wf = static_cast<float>(wi);
    for (size_t v = 0; v < dst.positions.size(); ++v) dst.positions[v] += wf * t.positionDeltas[v];
    if (targetNormals_)
      for (size_t v = 0; v < dst.normals.size(); ++v) dst.normals[v] += wf * t.normalDeltas[v];
  }
  if (targetNormals_) {
    for (auto& nrm : dst.normals) {
      const float len = glm::length(nrm);
      if (len > 1e-6f) nrm /= len;
    }
  } else if (std::any_of(w.begin(), w.end(), [](double x) { return x != 0; })) {
    recomputeNormals(dst);
  }
}

}  // namespace fala::face
