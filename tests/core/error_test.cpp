// The error taxonomy of docs/ARCHITECTURE.md: each kind of error reaching the
// front end maps to its own exit code and message prefix.
#include "fala/core/error.h"

#include <filesystem>
#include <new>
#include <stdexcept>
#include <system_error>

#include <gtest/gtest.h>

namespace fala {
namespace {

TEST(ErrorReport, EachKindHasItsOwnExitCode) {
  const InputError input({"p.toml", 3, "noise.snrs_db"}, "expected a number");
  const ErrorReport r = reportError(input);
  EXPECT_EQ(r.exitCode, kExitInputError);
  EXPECT_EQ(r.text, "error: p.toml:3: noise.snrs_db: expected a number");

  EXPECT_EQ(reportError(CheckFailed("2 of 10 files failed")).exitCode, kExitCheckFailed);
  EXPECT_EQ(reportError(CheckFailed("x")).text, "check failed: x");
  EXPECT_EQ(reportError(SystemError("cannot write out.mkv")).exitCode, kExitSystemError);
  EXPECT_EQ(reportError(SystemError("cannot write out.mkv")).text, "system error: cannot write out.mkv");
  EXPECT_EQ(reportError(std::bad_alloc()).exitCode, kExitSystemError);
  const std::filesystem::filesystem_error fsError("cannot stat", std::make_error_code(std::errc::io_error));
  EXPECT_EQ(reportError(fsError).exitCode, kExitSystemError);
}

TEST(ErrorReport, BrokenInvariantsAreInternalErrorsNotCheckFailures) {
  // Before issue 16 all of these exited 1, the code of "a check found problems".
  for (const ErrorReport& r : {reportError(InternalError("Session::current: no current trial")),
                               reportError(std::logic_error("finish called twice")),
                               reportError(std::invalid_argument("capacity must be >= 1")),
                               reportError(std::out_of_range("vector::at")),
                               reportError(std::runtime_error("an exception no layer translated"))}) {
    EXPECT_EQ(r.exitCode, kExitInternalError) << r.text;
    EXPECT_EQ(r.text.rfind("internal error (a bug of fala; please report it", 0), 0u) << r.text;
  }
  EXPECT_NE(reportError(InternalError("Session::current: no current trial")).text.find("no current trial"),
            std::string::npos);
}

TEST(ErrorReport, ExitCodesAreDistinct) {
  const int codes[] = {kExitOk, kExitCheckFailed, kExitInputError, kExitSystemError, kExitInternalError};
  for (size_t i = 0; i < std::size(codes); ++i)
    for (size_t j = i + 1; j < std::size(codes); ++j) EXPECT_NE(codes[i], codes[j]);
}

}  // namespace
}  // namespace fala
