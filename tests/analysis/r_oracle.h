// Helpers for the tests that compare fala's statistics with R (the oracle).
// R's values are committed (tests/reference/r-oracle/, see runRscriptCached):
// R (r-base-core, r-cran-lme4; scripts/install-deps.sh) is needed only to
// regenerate them; without it a regeneration FAILS, never skips.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fala/core/files.h"

#include "support/test_support.h"

namespace fala::analysis::test {

inline bool haveRscript() {
  return std::system("command -v Rscript >/dev/null 2>&1") == 0;
}

/// Runs tests/fixtures/analysis/<script> with arguments; returns false (after
/// ADD_FAILURE) when R is missing or the script fails.
inline bool runRscript(const std::string& script, const std::vector<std::string>& args) {
  if (!haveRscript()) {
    ADD_FAILURE() << "Rscript not found: the analysis oracle tests need R. Install r-base-core r-cran-lme4 "
                     "(scripts/install-deps.sh does).";
    return false;
  }
  std::string cmd = "Rscript --vanilla '" + fala::test::fixture("analysis/" + script).string() + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) ADD_FAILURE() << "Rscript failed (" << rc << "): " << cmd;
  return rc == 0;
}

/// The R oracle's values are committed (tests/reference/r-oracle/): a test
/// needs R only to regenerate them. The file of a script and its inputs is
/// "<script>-<first 16 hex of SHA-256(script text, extra argument, input
/// hashes)>.csv", so a changed simulation or script finds no reference and
/// fails, saying how to regenerate:
///   FALA_REGENERATE_REFERENCES=1 ctest -R 'AnalysisOracle|AnalysisGlmm'
/// runs Rscript and writes the new files into the source tree, to be committed.
inline std::filesystem::path rReference(const std::string& script, const std::string& key) {
  const std::string stem = std::filesystem::path(script).stem().string();
  return std::filesystem::path(FALA_SOURCE_DIR) / "tests" / "reference" / "r-oracle" /
         (stem + "-" + fala::sha256Hex(key).substr(0, 16) + ".csv");
}

inline bool regeneratingReferences() {
  const char* v = std::getenv("FALA_REGENERATE_REFERENCES");
  return v && std::string(v) == "1";
}

/// Copies the committed R values for this script and these inputs to `out`;
/// with FALA_REGENERATE_REFERENCES=1, runs R first and commits nothing but
/// the file in the source tree.
inline bool runRscriptCached(const std::string& script, const std::vector<std::string>& inputs,
                             const std::string& extraArg, const std::filesystem::path& out) {
  std::string key = fala::readFile(fala::test::fixture("analysis/" + script)) + extraArg;
  for (const auto& in : inputs) key += fala::sha256File(in);
  const std::filesystem::path reference = rReference(script, key);
  if (!std::filesystem::exists(reference)) {
    if (!regeneratingReferences()) {
      ADD_FAILURE() << "no committed R oracle values " << reference.filename()
                    << " for these inputs (the simulation or " << script
                    << " changed): regenerate them with R, FALA_REGENERATE_REFERENCES=1 ctest -R "
                       "'AnalysisOracle|AnalysisGlmm', and commit tests/reference/r-oracle/";
      return false;
    }
    std::filesystem::create_directories(reference.parent_path());
    std::vector<std::string> args = inputs;
    const auto temp = reference.string() + ".tmp-" + std::to_string(::getpid());
    args.push_back(temp);
    if (!extraArg.empty()) args.push_back(extraArg);
    if (!runRscript(script, args)) return false;
    std::filesystem::rename(temp, reference);
  }
  std::filesystem::copy_file(reference, out, std::filesystem::copy_options::overwrite_existing);
  return true;
}

/// Reads "key,value" lines written by an oracle script.
inline std::map<std::string, double> readKeyValues(const std::filesystem::path& path) {
  std::map<std::string, double> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const size_t comma = line.rfind(',');
    if (comma == std::string::npos) continue;
    const std::string value = line.substr(comma + 1);
    out[line.substr(0, comma)] =
        value == "NA" || value == "NaN" ? std::nan("") : std::strtod(value.c_str(), nullptr);
  }
  return out;
}

/// |actual − expected| ≤ tol · max(|expected|, 1e-300)
inline ::testing::AssertionResult nearRel(double actual, double expected, double tol) {
  const double scale = std::max(std::fabs(expected), 1e-300);
  if (std::fabs(actual - expected) <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << actual << " vs expected " << expected << " (rel. error "
         << std::fabs(actual - expected) / scale << " > " << tol << ")";
}

/// p-values: relative 1e-8, on log p when p < 1e-10 (where relative error in p is meaningless).
inline ::testing::AssertionResult nearP(double actual, double expected, double tol = 1e-8) {
  if (expected < 1e-10 && expected > 0 && actual > 0)
    return nearRel(std::log(actual), std::log(expected), tol);
  return nearRel(actual, expected, tol);
}

}  // namespace fala::analysis::test
