#include "fala/core/files.h"

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "fala/core/error.h"

#include "support/test_support.h"

namespace fala {
namespace {
namespace fs = std::filesystem;

TEST(Files, ReadMissingFileNamesIt) {
  try {
    readFile("/nonexistent/fala/x.TextGrid");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/fala/x.TextGrid"), std::string::npos);
  }
}

TEST(Files, AtomicOutputLeavesNothingWithoutCommit) {
  const fs::path dir = test::scratchDir("atomic");
  const fs::path target = dir / "out.bin";
  {
    AtomicOutput out(target);
    test::writeText(out.tempPath(), "partial");
    // destroyed without commit: as after an exception
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(dir));
  {
    AtomicOutput out(target);
    test::writeText(out.tempPath(), "complete");
    out.commit();
  }
  EXPECT_EQ(readFile(target), "complete");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

// Sync::Deferred renames without fsync: the file is complete under its name,
// no temporary is left; syncFilesystem flushes it, and names a missing folder.
TEST(Files, DeferredSyncWritesTheSameFileAndSyncFilesystemNamesABadFolder) {
  const fs::path dir = test::scratchDir("files-deferred");
  writeFileAtomic(dir / "a.txt", "deferred", Sync::Deferred);
  EXPECT_EQ(readFile(dir / "a.txt"), "deferred");
  size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);
  EXPECT_NO_THROW(syncFilesystem(dir));
  try {
    syncFilesystem(dir / "missing");
    FAIL() << "no error for a missing folder";
  } catch (const SystemError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

TEST(Files, StaleTemporariesOfDeadProcessesAreRemovedAndNothingElse) {
  const fs::path dir = test::scratchDir("stale");
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  int status = 0;
  ::waitpid(dead, &status, 0);  // reaped: no process has this pid now
  const std::string d = std::to_string(dead), me = std::to_string(::getpid());
  const std::vector<std::string> stale = {"results.json.tmp-" + d + "-0", "index.html.tmp-" + d + "-17"};
  const std::vector<std::string> kept = {
      "results.json",                   // a real output
      "results.json.tmp-" + me + "-3",  // a live process's (this one's) temporary
      "notes.tmp-" + d,                 // not AtomicOutput's pattern (no counter)
      "notes.tmp-" + d + "-x",          // nor this
      "trials.tmp-abc-1",               // nor this
  };
  for (const auto& f : stale) test::writeText(dir / f, "partial");
  for (const auto& f : kept) test::writeText(dir / f, "keep");
  fs::create_directory(dir / ("plots.tmp-" + d + "-2"));  // a folder is never removed
  EXPECT_EQ(removeStaleTemporaries(dir), 2);
  for (const auto& f : stale) EXPECT_FALSE(fs::exists(dir / f)) << f;
  for (const auto& f : kept) EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_TRUE(fs::is_directory(dir / ("plots.tmp-" + d + "-2")));
  EXPECT_EQ(removeStaleTemporaries(dir / "missing"), 0);
}

TEST(Files, Sha256KnownVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Files, AMissingBundledDataFileIsAnEnvironmentError) {
  // The installation lacks it, not the user's input: SystemError (exit 3),
  // naming the file and every place searched.
  try {
    findDataFile("visemes/no-such-model.toml");
    FAIL() << "expected SystemError";
  } catch (const SystemError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("visemes/no-such-model.toml: bundled data file not found", 0), 0u) << what;
    EXPECT_NE(what.find("searched"), std::string::npos) << what;
    EXPECT_EQ(reportError(e).exitCode, kExitSystemError);
  }
}

TEST(Error, LocationFormatting) {
  const InputError e({"p.toml", 12, "snr_db"}, "expected a number");
  EXPECT_STREQ(e.what(), "p.toml:12: snr_db: expected a number");
}

}  // namespace
}  // namespace fala
