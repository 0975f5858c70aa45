// Synthetic fiducial tracks from a known viseme set, for the round trip of
// `fala derive` and its benchmark. The path is NOT fala's Hermite
// interpolation (eq. 1): per coordinate, point-to-point minimum-jerk movements
// (Hogan 1984; Flash & Hogan 1985) from each target to the next, each target
// reached at its own instant with zero velocity and acceleration.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fala::test {

struct KnownViseme {
  std::string name;
  std::string group;                 ///< homophene group of the base model (cdv)
  std::array<double, 12> target{};   ///< mm from rest, head frame
  std::array<double, 4> instants{};  ///< fraction of the segment, per point
};

struct KnownSet {
  std::vector<KnownViseme> visemes;
  /// (group, context) → viseme name: Table I keys for consonants, "L|R" for vowels.
  std::map<std::pair<std::string, std::string>, std::string> contextViseme;
  const KnownViseme& of(const std::string& group, const std::string& context) const;
};

/// Four consonant groups with 2, 3, 1 and 2 visemes (p, t, s, k) and the six
/// corpus vowels, one viseme each.
KnownSet knownVisemes();

struct SynthOptions {
  double rate_hz = 120;  ///< not the 29.97/30 fps of video
  double noise_mm = 0.2;
  bool headMotion = true;  ///< ±3°, ±5 mm rigid motion, measured by 4 markers
  int repetitions = 6;     ///< recordings, each with every 'CV1CV2 logatome once
  uint64_t seed = 7;
  double minDuration_s = 0;  ///< when > 0, recordings are filled to at least this long
};

/// Writes <dir>/rec<N>.csv and rec<N>.lab; returns the total duration (s).
double writeSyntheticCorpus(const std::filesystem::path& dir, const KnownSet& set,
                            const SynthOptions& options);

}  // namespace fala::test
