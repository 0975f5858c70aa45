// Errors shared by every fala module.
//
// Policy (docs/ARCHITECTURE.md, "Errors"): problems with outside input
// (files, protocols, recordings) throw InputError, whose message names the
// file, the line or key, and what was expected. Library code throws; only the
// `fala` front end catches, prints and maps to an exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace fala {

/// Where in an outside input a problem was found. Any field may be empty/0.
struct SourceLocation {
  std::string file;  ///< path as the user gave it
  int line = 0;      ///< 1-based; 0 = unknown / whole file
  std::string key;   ///< e.g. a TOML key path or CSV column

  /// "file:line:key" with the empty parts left out.
  std::string str() const;
};

/// Base of all fala errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad outside input. what() is "<file>:<line>: <key>: <message>".
class InputError : public Error {
 public:
  InputError(SourceLocation where, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

/// A system call or library failed (I/O, GL, codec) for reasons not in the input.
class SystemError : public Error {
 public:
  using Error::Error;
};

}  // namespace fala
