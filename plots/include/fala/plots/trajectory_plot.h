// A picture of a trajectory: the fiducial coordinates against time with the
// phones and visemes marked, for looking at what the viseme model does.
#pragma once

#include <filesystem>
#include <string>

#include "fala/motion/trajectory.h"
#include "fala/visemes/viseme.h"

namespace fala::plots {

/// Writes a PNG (or SVG, by extension) with three panels: vertical motion
/// (P1y, P3y, P4y), protrusion (P1z, P3z) and mouth-corner spread (P2x), all
/// in mm from rest, with the phone intervals and target instants marked.
void plotTrajectory(const motion::FiducialTrajectory& trajectory, const visemes::VisemeTrack& track,
                    const std::filesystem::path& out, const std::string& title);

}  // namespace fala::plots
