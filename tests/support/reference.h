// Comparisons with committed reference outputs (tests/reference/…), in the
// manner of OpenImageIO's testsuite: a command's output is compared with the
// file committed beside the tests, numbers within a stated tolerance.
// FALA_REGENERATE_REFERENCES=1 writes the actual output as the new reference
// instead (then review the diff and commit it).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fala::test {

/// tests/reference/<relative> in the source tree.
std::filesystem::path referenceFile(const std::string& relative);

/// FALA_REGENERATE_REFERENCES=1
bool regeneratingReferences();

/// Delimited text (CSV, TSV) against the reference, cell by cell: cells that
/// both read as numbers may differ by `tolerance` (absolute), all others must
/// be equal; the first difference is named by line and column.
::testing::AssertionResult matchesReferenceTable(const std::string& actual, const std::string& relative,
                                                 char separator, double tolerance);

/// JSON against the reference: numbers within `tolerance` relative (to
/// max(|reference|, 1)), strings, booleans, nulls and structure equal; the
/// keys in `ignored` (at any depth: paths, versions, times) are left out.
::testing::AssertionResult matchesReferenceJson(const std::string& actual, const std::string& relative,
                                                double tolerance, const std::vector<std::string>& ignored);

}  // namespace fala::test
