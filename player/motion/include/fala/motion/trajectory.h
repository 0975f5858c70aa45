// Trajectories of the four fiducial points (paper §IV, eq. 1): between two
// consecutive articulatory targets L (at t_L) and R (at t_R), per point and
// axis, the cubic Hermite with zero derivative at both targets,
//   x(s) = L (2s³ − 3s² + 1) + R (−2s³ + 3s²),  s = (t − t_L) / (t_R − t_L).
#pragma once

#include <cstdint>
#include <vector>

#include "fala/visemes/viseme.h"

namespace fala::motion {

using visemes::Posture;

struct TrajectoryOptions {
  /// Inner pauses at least this long return to the rest posture in their
  /// middle (see docs/trajectories.md); shorter ones are bridged.
  double longPause_s = 0.30;
};

/// One articulatory target reached at t_s.
struct Knot {
  double t_s = 0;
  Posture posture;
  std::string viseme;  ///< for diagnostics
};

class FiducialTrajectory {
 public:
  FiducialTrajectory() = default;
  static FiducialTrajectory build(const visemes::VisemeTrack& track, const TrajectoryOptions& options = {});

  /// Posture at t_s (rest before the first and after the last knot).
  Posture at(double t_s) const;
  /// dPosture/dt in mm/s.
  Posture velocity(double t_s) const;

  const std::vector<Knot>& knots() const { return knots_; }

 private:
  std::vector<Knot> knots_;
};

/// Presentation time of frame k: exactly k / fps, never accumulated.
inline double frameTime(int64_t k, double fps) { return static_cast<double>(k) / fps; }

/// Number of frames whose presentation covers [0, duration_s]: the video
/// covers the audio, rounded up to whole frames.
int64_t framesCovering(double duration_s, double fps);

}  // namespace fala::motion
