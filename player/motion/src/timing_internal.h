// The two knot builders behind FiducialTrajectory::build (docs/trajectories.md).
#pragma once

#include "fala/motion/trajectory.h"

namespace fala::motion {

/// §IV as printed: one shared knot per segment at its instant (knot_placement.cpp).
FiducialTrajectory paperTrajectory(const visemes::VisemeTrack& track, const TrajectoryOptions& options);
/// Per-point instants, held contacts, undershoot at the speed limits (physiological_timing.cpp).
FiducialTrajectory physiologicalTrajectory(const visemes::VisemeTrack& track,
                                           const TrajectoryOptions& options);

}  // namespace fala::motion
