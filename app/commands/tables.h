// Text tables written by several subcommands (and the demo).
#pragma once

#include <string>

#include "fala/motion/trajectory.h"
#include "fala/visemes/viseme.h"

namespace fala::cli {

/// TSV: start_s end_s phone viseme target_s [rule].
std::string visemeTable(const visemes::VisemeTrack& track, bool withRule);

/// CSV: t_s,P1x,…,P4z for frames 0 … frames−1 at k / fps.
std::string trajectoryTable(const motion::FiducialTrajectory& trajectory, double fps, int64_t frames);

}  // namespace fala::cli
