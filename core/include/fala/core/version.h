// The version of this build of fala and the git commit it was built from.
#pragma once

#include <string>

namespace fala {

std::string versionString();  ///< e.g. "0.1.0"
std::string gitCommit();      ///< short hash, "-dirty" suffix for local changes
std::string versionLine();    ///< "fala 0.1.0 (commit abcdef123456)"

}  // namespace fala
