// Without a display the window must fail with a clear SystemError, not crash.
#include <cstdlib>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/render/window.h"

namespace fala::render {
namespace {

// Unsets an environment variable for the scope, restoring it afterwards.
class ScopedUnset {
 public:
  explicit ScopedUnset(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) saved_ = v;
    unsetenv(name);
  }
  ~ScopedUnset() {
    if (saved_) setenv(name_, saved_->c_str(), 1);
  }

 private:
  const char* name_;
  std::optional<std::string> saved_;
};

TEST(WindowWithoutDisplay, ThrowsSystemErrorSuggestingXvfb) {
  ScopedUnset display("DISPLAY"), wayland("WAYLAND_DISPLAY");
  try {
    Window window;
    FAIL() << "a window opened with no display";
  } catch (const SystemError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no display"), std::string::npos) << what;
    EXPECT_NE(what.find("xvfb-run"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace fala::render
