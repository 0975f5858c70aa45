// The folder of a built stimulus set checked as a whole (docs/stimuli.md,
// "The set folder as a whole"), before any file in it is trusted: by
// `fala stimuli verify` and by every session that opens the set.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fala/stimuli/protocol.h"

namespace fala::stimuli {

struct SetFolderCheck {
  std::optional<Protocol> protocol;   ///< <dir>/protocol.toml, when it could be read
  std::vector<std::string> problems;  ///< one line per problem, empty when the folder is whole
  bool ok() const { return problems.empty(); }
};

/// Checks `manifestText` (the bytes of <dir>/manifest.json) against itself,
/// the folder and the protocol it was built from:
/// - `manifest_sha256` equals the manifest's content hash (manifestContentHash):
///   no value in it was edited since the build;
/// - <dir>/protocol.toml exists, loads, and its SHA-256 is `protocol_sha256`;
/// - the entries are exactly the protocol's items × SNRs × conditions, each
///   once (item and condition ids known, `target_snr_db` one of the
///   protocol's SNRs), and no file is listed twice;
/// - every path it names (`file`, `clean_speech`, `master`) is relative and
///   stays inside `dir` (no "..", no absolute path, no symbolic link out).
/// Never throws for a bad manifest: every problem is a line of the result.
SetFolderCheck checkSetFolder(const std::filesystem::path& dir, std::string_view manifestText);

/// Whether `relative` names a path inside `dir`: relative, no ".." or root,
/// and (when it exists) not leading out of `dir` through a symbolic link.
bool staysInside(const std::filesystem::path& dir, std::string_view relative);

}  // namespace fala::stimuli
