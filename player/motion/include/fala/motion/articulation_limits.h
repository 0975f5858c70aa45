// How fast the articulators can move and how contacts are held: the data of
// the physiological timing (docs/trajectories.md, "Physiological timing").
// The numbers live in data/articulation/limits.toml with their sources.
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "fala/visemes/viseme.h"

namespace fala::motion {

struct ArticulationLimits {
  /// Peak speed each fiducial point P1..P4 may reach between two targets, mm/s
  /// (the magnitude of its 3-D velocity).
  std::array<double, visemes::kFiducialCount> maxSpeed_mm_s{150, 150, 250, 150};
  /// Peak rate of change of the lip aperture (P1y − P3y), mm/s.
  double maxApertureSpeed_mm_s = 140;
  /// How far beyond contact the lips aim at a bilabial closure (the virtual
  /// target of Löfqvist & Gracco 1997): the aperture target is −overlap, mm.
  /// The face stops the lips at contact; the overlap is their compression.
  double bilabialOverlap_mm = 1.5;
  /// Contact onset and release are placed on the acoustic boundaries of the
  /// segment plus these offsets, seconds (negative: earlier).
  double contactOnsetOffset_s = 0.0;
  double contactReleaseOffset_s = 0.0;
  std::string source;  ///< the file the limits came from

  /// Reads a limits file; InputError (file:line:key) on any problem.
  static ArticulationLimits load(const std::filesystem::path& path);
  /// data/articulation/limits.toml (cached after the first call).
  static const ArticulationLimits& builtin();
};

}  // namespace fala::motion
