#include "fala/core/error.h"

namespace fala {

std::string SourceLocation::str() const {
  std::string out = file;
  if (line > 0) out += (out.empty() ? "line " : ":") + std::to_string(line);
  if (!key.empty()) out += (out.empty() ? "" : ": ") + key;
  return out;
}

static std::string compose(const SourceLocation& where, const std::string& message) {
  const std::string place = where.str();
  return place.empty() ? message : place + ": " + message;
}

InputError::InputError(SourceLocation where, const std::string& message)
    : Error(compose(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace fala
