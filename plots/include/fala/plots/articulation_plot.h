// The articulation plot of `fala articulation` (docs/articulation.md).
#pragma once

#include <filesystem>
#include <string>

#include "fala/motion/articulation_report.h"
#include "fala/motion/trajectory.h"
#include "fala/visemes/viseme.h"

namespace fala::plots {

/// Writes a PNG or SVG (by extension): the visible lip aperture, P1y/P3y/P4y and
/// the four points' speeds against time, phone boundaries and contacts marked.
void plotArticulation(const motion::FiducialTrajectory& trajectory, const visemes::VisemeTrack& track,
                      const motion::ArticulationOptions& options, const std::filesystem::path& out,
                      const std::string& title);

}  // namespace fala::plots
