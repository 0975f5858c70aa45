// Trajectories of the four fiducial points (paper §IV, eq. 1): between two
// consecutive articulatory targets L (at t_L) and R (at t_R), per point and
// axis, the cubic Hermite with zero derivative at both targets,
//   x(s) = L (2s³ − 3s² + 1) + R (−2s³ + 3s²),  s = (t − t_L) / (t_R − t_L).
// The knot placement rules (leading/trailing rest, inner pauses, ordering of
// targets) are in docs/trajectories.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fala/visemes/viseme.h"

namespace fala::motion {

using visemes::Posture;

struct TrajectoryOptions {
  /// How long before the first target the face leaves the rest posture, at
  /// most (it never leaves before the utterance's first sample), seconds.
  double anticipation_s = 0.20;
  /// How long after the last target the face is back at rest, at most, seconds.
  double release_s = 0.20;
  /// Inner pauses at least this long return to the rest posture between their
  /// neighbours' targets; shorter ones are bridged by one Hermite segment.
  double longPause_s = 0.30;
};

/// One articulatory target reached at t_s.
struct Knot {
  double t_s = 0;
  Posture posture;
  std::string viseme;  ///< for diagnostics ("rest" for rest knots)
  bool moved = false;  ///< t_s was moved to keep knots in order (see docs)
};

class FiducialTrajectory {
 public:
  FiducialTrajectory() = default;
  explicit FiducialTrajectory(std::vector<Knot> knots);  ///< knots strictly increasing in t_s
  static FiducialTrajectory build(const visemes::VisemeTrack& track, const TrajectoryOptions& options = {});

  /// Posture at t_s (the first knot's before it, the last knot's after it;
  /// rest when there are no knots).
  Posture at(double t_s) const;
  /// dPosture/dt in mm/s.
  Posture velocity(double t_s) const;

  /// Postures at frames 0 … count−1 of a clip at `fps` (frame k at k / fps).
  std::vector<Posture> sample(double fps, int64_t count) const;

  const std::vector<Knot>& knots() const { return knots_; }

 private:
  size_t intervalIndex(double t_s) const;  ///< i such that knots_[i].t_s <= t < knots_[i+1].t_s
  std::vector<Knot> knots_;
};

/// Presentation time of frame k: exactly k / fps, never accumulated.
inline double frameTime(int64_t k, double fps) { return static_cast<double>(k) / fps; }

/// Number of frames whose presentation covers [0, duration_s]: the video
/// covers the audio, rounded up to whole frames (within 1e-9 of a frame
/// boundary counts as on it).
int64_t framesCovering(double duration_s, double fps);

}  // namespace fala::motion
