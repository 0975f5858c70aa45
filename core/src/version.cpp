#include "fala/core/version.h"

#include "fala/core/version_info.h"

namespace fala {

std::string versionString() {
  return FALA_VERSION_STRING;
}
std::string gitCommit() {
  return FALA_GIT_COMMIT;
}
std::string versionLine() {
  return "fala " + versionString() + " (commit " + gitCommit() + ")";
}

}  // namespace fala
