#include "fala/core/files.h"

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

TEST(Files, Sha256KnownVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Files, FindDataFileReportsSearchedPlaces) {
  try {
    findDataFile("visemes/no-such-model.toml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("searched"), std::string::npos);
  }
}

TEST(Error, LocationFormatting) {
  const InputError e({"p.toml", 12, "snr_db"}, "expected a number");
  EXPECT_STREQ(e.what(), "p.toml:12: snr_db: expected a number");
}

}  // namespace
}  // namespace fala
