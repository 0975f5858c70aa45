// Trajectories of the four fiducial points (paper §IV, eq. 1): between two
// consecutive articulatory targets L (at t_L) and R (at t_R), per point and
// axis, the cubic Hermite with zero derivative at both targets,
//   x(s) = L (2s³ − 3s² + 1) + R (−2s³ + 3s²),  s = (t − t_L) / (t_R − t_L).
// The knot placement rules (leading/trailing rest, inner pauses, ordering of
// targets) are in docs/trajectories.md.
//
// Two timings build the knots (docs/trajectories.md):
// - Paper: one knot per segment at the viseme's instant, every point at the
//   same instants, joined by eq. 1 whatever the time between them (§IV).
// - Physiological (default): each point at its own instant; contacts ([p b m],
//   [f v]) held from the acoustic onset to the release; a point that cannot
//   reach a target at the speeds of data/articulation/limits.toml falls short
//   of it (undershoot). Still eq. 1 between consecutive knots, so C¹.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fala/motion/articulation_limits.h"
#include "fala/motion/tongue.h"
#include "fala/visemes/viseme.h"

namespace fala::motion {

using visemes::Posture;

enum class Timing { Paper, Physiological };
/// "paper" or "physiological".
std::string_view timingName(Timing timing);
/// Parses "paper" or "physiological"; InputError naming `key` otherwise.
Timing parseTiming(std::string_view name, const std::string& key);

struct TrajectoryOptions {
  /// How long before the first target the face leaves the rest posture, at
  /// most (it never leaves before the utterance's first sample), seconds.
  double anticipation_s = 0.20;
  /// How long after the last target the face is back at rest, at most, seconds.
  double release_s = 0.20;
  /// Inner pauses at least this long return to the rest posture between their
  /// neighbours' targets; shorter ones are bridged by one Hermite segment.
  double longPause_s = 0.30;
  Timing timing = Timing::Physiological;
  /// Speed limits and contact rules of the physiological timing; null: the
  /// bundled data/articulation/limits.toml.
  const ArticulationLimits* limits = nullptr;
  /// Lip aperture at rest of the viseme model (VisemeModel::restLipGap_mm):
  /// the aperture is restLipGap_mm + P1y − P3y.
  double restLipGap_mm = 0.0;
  /// Fill in the tongue (Posture::tongue, tongue.h); targets: null = the
  /// bundled data/articulation/tongue.toml.
  bool tongue = true;
  const TongueTargets* tongueTargets = nullptr;
};

/// One articulatory target reached at t_s.
struct Knot {
  double t_s = 0;
  Posture posture;
  std::string viseme;  ///< for diagnostics ("rest" for rest knots)
  bool moved = false;  ///< t_s was moved to keep knots in order (see docs)
};

/// One point's knot under the physiological timing.
struct PointKnot {
  enum class Role { Target, ContactOnset, ContactRelease, Rest };
  double t_s = 0;
  glm::dvec3 value{0.0};   ///< where the point is at t_s (mm from rest, head frame)
  glm::dvec3 target{0.0};  ///< where the viseme asked it to be; value differs by the undershoot
  std::string viseme;      ///< "rest" for rest knots
  Role role = Role::Target;
  bool fixed = false;  ///< always reached (contacts, the leading and trailing rest)
  bool moved = false;  ///< t_s moved to keep knots in order, or to time a contact
  size_t segment = 0;  ///< index in the viseme track (rest knots: the nearest segment)
};

class FiducialTrajectory {
 public:
  FiducialTrajectory() = default;
  explicit FiducialTrajectory(std::vector<Knot> knots);  ///< knots strictly increasing in t_s
  /// Each point's own knots, each list strictly increasing in t_s.
  explicit FiducialTrajectory(std::array<std::vector<PointKnot>, visemes::kFiducialCount> points);
  static FiducialTrajectory build(const visemes::VisemeTrack& track, const TrajectoryOptions& options = {});

  /// Posture at t_s (the first knot's before it, the last knot's after it;
  /// rest when there are no knots).
  Posture at(double t_s) const;
  /// dPosture/dt in mm/s.
  Posture velocity(double t_s) const;

  /// Postures at frames 0 … count−1 of a clip at `fps` (frame k at k / fps).
  std::vector<Posture> sample(double fps, int64_t count) const;

  /// The shared knots of the paper timing (empty under the physiological one).
  const std::vector<Knot>& knots() const { return knots_; }
  /// Point p's knots (both timings).
  const std::vector<PointKnot>& pointKnots(int p) const { return points_[static_cast<size_t>(p)]; }
  Timing timing() const { return timing_; }

 private:
  std::vector<Knot> knots_;
  std::array<std::vector<PointKnot>, visemes::kFiducialCount> points_;
  std::array<std::vector<double>, visemes::kFiducialCount> times_;  ///< points_[p][i].t_s, for the search
  std::vector<TongueKnot> tongue_;  ///< the tongue's track (Posture::tongue), empty: rest
  Timing timing_ = Timing::Paper;
};

/// The CSV of `fala trajectory`: "t_s,P1x,…,P4z" then one row per frame k at
/// k / fps (t_s to 6 decimals, mm to 4), frames 0 … frames − 1.
std::string trajectoryCsv(const FiducialTrajectory& trajectory, double fps, int64_t frames);

/// Presentation time of frame k: exactly k / fps, never accumulated.
inline double frameTime(int64_t k, double fps) {
  return static_cast<double>(k) / fps;
}

/// Number of frames whose presentation covers [0, duration_s]: the video
/// covers the audio, rounded up to whole frames (within 1e-9 of a frame
/// boundary counts as on it).
int64_t framesCovering(double duration_s, double fps);

}  // namespace fala::motion
