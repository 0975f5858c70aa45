// Errors shared by every fala module.
//
// Policy (docs/ARCHITECTURE.md, "Errors and exit codes"): problems with
// outside input (files, protocols, recordings, options) throw InputError, whose
// message names the file, the line or key, and what was expected (exit 2); the
// environment (I/O, GL, audio device, a missing bundled data file) throws
// SystemError (exit 3); a broken invariant of fala itself (a bug) throws
// InternalError (exit 4). A command whose check found problems (`stimuli
// verify`) throws CheckFailed (exit 1). Library code throws; only the `fala`
// front end catches, prints and maps to an exit code.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>

namespace fala {

/// Where in an outside input a problem was found. Any field may be empty/0.
struct SourceLocation {
  std::string file;  ///< path as the user gave it
  int line = 0;      ///< 1-based; 0 = unknown / whole file
  std::string key;   ///< e.g. a TOML key path or CSV column
  int column = 0;    ///< 1-based, in code points; 0 = unknown (shown only with a line)

  /// "file:line:col: key" with the unknown parts left out: the one location
  /// format of every fala message.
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

/// A system call or library failed (I/O, GL, codec) for reasons not in the
/// input, or the installation lacks a bundled data file: the environment.
class SystemError : public Error {
 public:
  using Error::Error;
};

/// A broken invariant of fala itself: a bug, never the user's input. what()
/// says which invariant; the front end asks for a report.
class InternalError : public Error {
 public:
  using Error::Error;
};

/// A check the user asked for found problems (already reported on stdout);
/// what() is the one-line summary.
class CheckFailed : public Error {
 public:
  using Error::Error;
};

/// Exit codes of the `fala` binary, one per kind of error above.
enum ExitCode : int {
  kExitOk = 0,
  kExitCheckFailed = 1,    ///< CheckFailed
  kExitInputError = 2,     ///< InputError (and a command line CLI11 refuses)
  kExitSystemError = 3,    ///< SystemError, std::system_error, std::bad_alloc
  kExitInternalError = 4,  ///< InternalError, std::logic_error, any exception no layer translated
};

/// What the front end prints and returns for an exception that reached it.
struct ErrorReport {
  ExitCode exitCode;
  std::string text;  ///< "error: …", "system error: …", "internal error (…): …"
};
ErrorReport reportError(const std::exception& e);

}  // namespace fala
