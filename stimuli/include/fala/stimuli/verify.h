// `fala stimuli verify`: re-measures a built stimulus set from its files alone
// (docs/stimuli.md §9). Every failure is collected; none stops the check.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fala::stimuli {

struct VerifyOptions {
  double snrTolerance_db = 0.05;  ///< issue 4: measured SNR within ±0.05 dB of its target
};

struct VerifyReport {
  size_t filesChecked = 0;
  std::vector<std::string> failures;  ///< one line per failure, "<file>: what is wrong"
  bool ok() const { return failures.empty(); }
};

/// Reads `dir`/manifest.json, checks the folder as a whole (checkSetFolder:
/// the manifest's own hash, protocol.toml and its hash, one entry per
/// stimulus of the protocol, no file twice, every path inside `dir`; rows
/// naming a path outside are not read) and every file it lists: present; SHA-256
/// as recorded; audio decoded with fala::media::ClipReader giving back the SNR
/// over the logatome within the tolerance (noise isolated as decoded mix −
/// G·g_s·clean speech placed at the lead-in), no sample above the peak limit,
/// the same samples in every condition of an item × SNR; video frames =
/// ceil(duration × fps). InputError when the manifest itself is unreadable.
VerifyReport verifySet(const std::filesystem::path& dir, const VerifyOptions& options = {});

}  // namespace fala::stimuli
