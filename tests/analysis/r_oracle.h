// Helpers for the tests that compare fala's statistics with R (the oracle).
// R is a test dependency (r-base-core, r-cran-lme4; scripts/install-deps.sh):
// when Rscript is missing these tests FAIL, never skip.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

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

/// As runRscript, writing `out`, but reuses an earlier result for the same script
/// text and input files (ctest runs each test in its own process; this keeps one
/// R run per dataset). The cache lives in the system temp folder, keyed by SHA-256.
inline bool runRscriptCached(const std::string& script, const std::vector<std::string>& inputs,
                             const std::string& extraArg, const std::filesystem::path& out) {
  std::string key = fala::readFile(fala::test::fixture("analysis/" + script)) + extraArg;
  for (const auto& in : inputs) key += fala::sha256File(in);
  const auto cached =
      std::filesystem::temp_directory_path() / ("fala-r-oracle-" + fala::sha256Hex(key) + ".csv");
  if (!std::filesystem::exists(cached)) {
    std::vector<std::string> args = inputs;
    const auto temp = cached.string() + ".tmp-" + std::to_string(::getpid());
    args.push_back(temp);
    if (!extraArg.empty()) args.push_back(extraArg);
    if (!runRscript(script, args)) return false;
    std::filesystem::rename(temp, cached);
  }
  std::filesystem::copy_file(cached, out, std::filesystem::copy_options::overwrite_existing);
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
