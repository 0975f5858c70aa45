// The tongue's track (docs/face.md "Tongue"): per viseme group, a tongue
// target from data/articulation/tongue.toml, reached at the segment's target
// instant with zero slope (cubic Hermite between targets, as eq. 1).
//
// Units: mm from the rest tongue, in the mandible's frame (visemes::Posture::tongue).
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "fala/visemes/viseme.h"

namespace fala::motion {

using TonguePose = std::array<double, 4>;  ///< visemes::TongueParameter order

class TongueTargets {
 public:
  /// Reads a tongue file; InputError (file:line:key) on any problem.
  static TongueTargets load(const std::filesystem::path& path);
  /// data/articulation/tongue.toml, read once per process.
  static const TongueTargets& builtin();
  /// The target of a viseme: its group (the name less trailing digits), or
  /// rest for a group the file does not list.
  TonguePose forViseme(std::string_view viseme) const;
  const std::map<std::string, TonguePose>& targets() const { return targets_; }

 private:
  std::map<std::string, TonguePose> targets_;
};

/// The group of a viseme name: "t2" -> "t", "ʃ1" -> "ʃ", "a" -> "a".
std::string tongueGroup(std::string_view viseme);

struct TongueKnot {
  double t_s = 0;
  TonguePose pose{};
};

/// Knots at each segment's target instant (strictly increasing times; a
/// segment whose target is not after the previous knot is skipped).
std::vector<TongueKnot> tongueKnots(const visemes::VisemeTrack& track, const TongueTargets& targets);

/// The pose at t_s: cubic Hermite with zero slopes between knots, held
/// before the first and after the last; rest when there are no knots.
TonguePose tongueAt(const std::vector<TongueKnot>& knots, double t_s);

}  // namespace fala::motion
