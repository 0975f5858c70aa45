#include "fala/core/error.h"

#include <new>
#include <system_error>

namespace fala {

std::string SourceLocation::str() const {
  std::string out = file;
  if (line > 0) out += (out.empty() ? "line " : ":") + std::to_string(line);
  if (line > 0 && column > 0) out += ":" + std::to_string(column);
  if (!key.empty()) out += (out.empty() ? "" : ": ") + key;
  return out;
}

static std::string compose(const SourceLocation& where, const std::string& message) {
  const std::string place = where.str();
  return place.empty() ? message : place + ": " + message;
}

ErrorReport reportError(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e)) return {kExitInputError, std::string("error: ") + e.what()};
  if (dynamic_cast<const CheckFailed*>(&e))
    return {kExitCheckFailed, std::string("check failed: ") + e.what()};
  if (dynamic_cast<const SystemError*>(&e) || dynamic_cast<const std::system_error*>(&e))
    return {kExitSystemError, std::string("system error: ") + e.what()};  // filesystem_error among them
  if (dynamic_cast<const std::bad_alloc*>(&e)) return {kExitSystemError, "system error: out of memory"};
  // InternalError, std::logic_error (invalid_argument, out_of_range: a library
  // called against its contract) and whatever no layer translated: a bug.
  return {kExitInternalError,
          std::string("internal error (a bug of fala; please report it with the command line): ") + e.what()};
}

InputError::InputError(SourceLocation where, const std::string& message)
    : Error(compose(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace fala
