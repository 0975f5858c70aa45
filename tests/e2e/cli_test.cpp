// End-to-end checks of the `fala` front end itself.
#include <gtest/gtest.h>

#include "fala/core/version.h"

#include "support/test_support.h"

namespace fala {
namespace {

TEST(Cli, VersionPrintsVersionAndCommit) {
  const auto r = test::runFala({"--version"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find(versionString()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("commit "), std::string::npos) << r.out;
}

TEST(Cli, UnknownSubcommandIsAnInputError) {
  const auto r = test::runFala({"no-such-command"});
  EXPECT_EQ(r.exitCode, 2);
}

TEST(Cli, NoSubcommandShowsUsage) {
  const auto r = test::runFala({});
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE((r.out + r.err).find("fala"), std::string::npos);
}

}  // namespace
}  // namespace fala
