// Measured fiducial tracks (§III): reading, gap handling and head-motion removal.
//
// Two inputs (docs/derive.md "Tracks"):
//   fala track CSV   t_s, P1_x … P4_z (mm), optional R1_x … Rn_z (n >= 3 rigid
//                    head-reference markers, the paper's helmet)
//   OpenFace 2.x     the 3-D landmark CSV (X_0 … Z_67, mm, camera frame) with
//                    its head pose (pose_Tx … pose_Rz)
// Coordinates after reading: head frame of DESIGN.md (x lateral, speaker's
// left +; y up; z forward), millimetres.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace fala::derive {

inline constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

/// A run of missing samples of one point (or of the head pose).
struct Gap {
  std::string what;           ///< "P1".."P4", or "head" (fewer than 3 markers / no pose)
  double start_s = 0;         ///< first missing sample's time
  double duration_s = 0;      ///< number of missing samples / rate
  bool interpolated = false;  ///< short gap filled; otherwise its samples stay missing
};

/// One recording's tracks, constant rate.
struct Tracks {
  std::filesystem::path file;
  std::string format;  ///< "fala-tracks" or "openface"
  double rate_hz = 0;
  double t0_s = 0;  ///< time of sample 0; sample k is at t0_s + k / rate_hz
  /// Per sample, P1..P4 in the head frame (mm, absolute, after head-motion
  /// removal); NaN where missing.
  std::vector<std::array<glm::dvec3, 4>> points;
  /// Raw reference markers in the lab frame (fala CSV only), per sample; NaN where missing.
  std::vector<std::vector<glm::dvec3>> markers;
  /// OpenFace head pose per sample (camera frame): rotation (rad, X-Y-Z Euler) and translation (mm).
  std::vector<std::array<double, 6>> pose;
  int referenceMarkers = 0;  ///< n of R1..Rn
  std::vector<Gap> gaps;
  bool headMotionRemoved = false;
  std::string headMotionMethod;    ///< "kabsch R1..Rn", "openface pose", or "none"
  double maxHeadRotation_deg = 0;  ///< the largest head rotation removed
  double maxHeadTranslation_mm = 0;

  size_t size() const { return points.size(); }
  double time(size_t k) const { return t0_s + static_cast<double>(k) / rate_hz; }
  double end_s() const { return points.empty() ? t0_s : time(points.size() - 1); }
};

struct TrackOptions {
  double maxInterpolatedGap_s = 0.05;  ///< longer gaps are excluded, shorter ones interpolated
  double rateTolerance = 0.01;         ///< allowed relative deviation of a sample interval
};

/// Reads a fala track CSV or an OpenFace 2.x CSV (detected from the header).
/// Head motion is NOT yet removed (that needs the rest interval). InputError
/// naming the file, the line and the column on any problem.
Tracks readTracks(const std::filesystem::path& file, const TrackOptions& options = {});

/// True when the header line is an OpenFace landmark CSV (has X_0 and Z_67).
bool isOpenFaceHeader(std::string_view headerLine);

/// The OpenFace 68-point landmark used for each fiducial point (docs/derive.md):
/// P1 = 51 (upper-lip middle, outer contour), P2 = 54 (the speaker's left
/// mouth corner), P3 = 57 (lower-lip middle, outer contour), P4 = 8 (chin tip).
inline constexpr std::array<int, 4> kOpenFaceLandmark = {51, 54, 57, 8};

/// Removes head motion: with reference markers, per sample the rigid transform
/// (Kabsch/Horn least squares) that maps the markers onto their mean positions
/// over [rest0_s, rest1_s] is applied to P1..P4; with an OpenFace pose, its
/// inverse. Samples without a usable transform become missing. Then short gaps
/// are interpolated and long ones reported (Tracks::gaps).
void removeHeadMotion(Tracks& tracks, double rest0_s, double rest1_s, const TrackOptions& options = {});

/// Fills missing runs of at most maxGap_s by linear interpolation (each point
/// on its own) and records every gap. Leading and trailing runs are never filled.
void fillGaps(Tracks& tracks, double maxGap_s);

/// The rigid transform (rotation matrix R row-major, translation t) that
/// minimises sum |R·from_i + t − to_i|² (Horn 1987, unit quaternions).
struct RigidTransform {
  std::array<double, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  glm::dvec3 t{0.0};
  glm::dvec3 apply(const glm::dvec3& p) const;
  double angle_deg() const;
};
RigidTransform fitRigid(const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to);

}  // namespace fala::derive
