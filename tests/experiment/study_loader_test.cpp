// openStimulusSet on malformed manifests: InputErrors naming manifest.json,
// never another exception (regressions found by fuzz/manifest_fuzzer).
#include "fala/experiment/study_loader.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"

#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;

// A set folder with the minimal protocol and `manifest` as its manifest.json.
fs::path setWith(const std::string& label, const std::string& manifestFixture) {
  const fs::path dir = test::scratchDir(label);
  fs::copy_file(test::fixture("protocols/minimal.toml"), dir / "protocol.toml");
  fs::copy_file(test::fixture("manifests/" + manifestFixture), dir / "manifest.json");
  return dir;
}

void expectManifestError(const fs::path& dir, const std::string& phrase) {
  try {
    openStimulusSet(dir, false);
    ADD_FAILURE() << "opened";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, (dir / "manifest.json").string()) << e.what();
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
  }
}

// nlohmann::json::type_error 306 ("cannot use value() with array") escaped before.
TEST(StudyLoader, ManifestTopLevelArray) {
  expectManifestError(setWith("manifest-array", "manifest_top_level_array.json"), "expected a JSON object");
}

// type_error 302 (a number read as a string) escaped before; the set-folder
// check (which reads protocol_sha256 first) names the protocol's hash.
TEST(StudyLoader, ManifestProtocolSha256Number) {
  expectManifestError(setWith("manifest-hash-number", "manifest_protocol_sha256_number.json"),
                      "protocol.toml: edited since the build");
}

}  // namespace
}  // namespace fala::experiment
