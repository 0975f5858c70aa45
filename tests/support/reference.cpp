#include "support/reference.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fala/core/files.h"

#include "support/test_support.h"

namespace fala::test {
namespace {

using nlohmann::json;

std::vector<std::vector<std::string>> cells(const std::string& text, char separator) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, separator)) row.push_back(cell);
    if (!line.empty() && line.back() == separator) row.emplace_back();
    rows.push_back(std::move(row));
  }
  return rows;
}

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// Writes the reference when regenerating; else reads it (failing when absent).
::testing::AssertionResult reference(const std::string& actual, const std::string& relative,
                                     std::string& out) {
  const std::filesystem::path path = referenceFile(relative);
  if (regeneratingReferences()) {
    writeText(path, actual);
    out = actual;
    return ::testing::AssertionSuccess() << "regenerated " << path;
  }
  if (!std::filesystem::exists(path))
    return ::testing::AssertionFailure()
           << "no reference " << path << " (FALA_REGENERATE_REFERENCES=1 writes it; review and commit it)";
  out = readFile(path);
  return ::testing::AssertionSuccess();
}

std::string compareJson(const json& a, const json& r, const std::string& where, double tolerance,
                        const std::vector<std::string>& ignored) {
  if (r.is_number() && a.is_number()) {
    const double x = a.get<double>(), y = r.get<double>();
    if (std::isnan(x) && std::isnan(y)) return {};
    if (std::fabs(x - y) <= tolerance * std::max(std::fabs(y), 1.0)) return {};
    return where + ": " + a.dump() + " vs reference " + r.dump();
  }
  if (a.type() != r.type()) return where + ": " + a.dump() + " vs reference " + r.dump() + " (types differ)";
  if (r.is_object()) {
    for (const auto& [key, value] : r.items()) {
      if (std::find(ignored.begin(), ignored.end(), key) != ignored.end()) continue;
      if (!a.contains(key)) return where + "." + key + ": missing";
      if (std::string d = compareJson(a[key], value, where + "." + key, tolerance, ignored); !d.empty())
        return d;
    }
    for (const auto& [key, value] : a.items())
      if (!r.contains(key) && std::find(ignored.begin(), ignored.end(), key) == ignored.end())
        return where + "." + key + ": not in the reference";
    return {};
  }
  if (r.is_array()) {
    if (a.size() != r.size())
      return where + ": " + std::to_string(a.size()) + " elements vs " + std::to_string(r.size()) +
             " in the reference";
    for (size_t i = 0; i < r.size(); ++i)
      if (std::string d = compareJson(a[i], r[i], where + "[" + std::to_string(i) + "]", tolerance, ignored);
          !d.empty())
        return d;
    return {};
  }
  return a == r ? std::string() : where + ": " + a.dump() + " vs reference " + r.dump();
}

// `j` without the ignored keys, at any depth (what a regenerated reference holds).
json withoutIgnored(json j, const std::vector<std::string>& ignored) {
  if (j.is_object()) {
    for (const std::string& k : ignored) j.erase(k);
    for (auto& [key, value] : j.items()) value = withoutIgnored(value, ignored);
  } else if (j.is_array()) {
    for (auto& value : j) value = withoutIgnored(value, ignored);
  }
  return j;
}

}  // namespace

std::filesystem::path referenceFile(const std::string& relative) {
  return sourceDir() / "tests" / "reference" / relative;
}

bool regeneratingReferences() {
  const char* v = std::getenv("FALA_REGENERATE_REFERENCES");
  return v && std::string(v) == "1";
}

::testing::AssertionResult matchesReferenceTable(const std::string& actual, const std::string& relative,
                                                 char separator, double tolerance) {
  std::string expected;
  if (auto r = reference(actual, relative, expected); !r) return r;
  const auto a = cells(actual, separator), e = cells(expected, separator);
  if (a.size() != e.size())
    return ::testing::AssertionFailure()
           << relative << ": " << a.size() << " lines vs " << e.size() << " in the reference";
  for (size_t i = 0; i < e.size(); ++i) {
    if (a[i].size() != e[i].size())
      return ::testing::AssertionFailure() << relative << ":" << i + 1 << ": " << a[i].size() << " cells vs "
                                           << e[i].size() << " in the reference";
    for (size_t j = 0; j < e[i].size(); ++j) {
      double x = 0, y = 0;
      const bool numeric = number(a[i][j], x) && number(e[i][j], y);
      if (numeric ? std::fabs(x - y) <= tolerance : a[i][j] == e[i][j]) continue;
      return ::testing::AssertionFailure()
             << relative << ":" << i + 1 << ": column " << j + 1 << ": \"" << a[i][j] << "\" vs reference \""
             << e[i][j] << "\"" << (numeric ? " (beyond the tolerance)" : "");
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult matchesReferenceJson(const std::string& actual, const std::string& relative,
                                                double tolerance, const std::vector<std::string>& ignored) {
  std::string expected;
  // A regenerated reference leaves out what is not compared (paths, versions, dates).
  const std::string kept = withoutIgnored(json::parse(actual), ignored).dump(1) + "\n";
  if (auto r = reference(kept, relative, expected); !r) return r;
  const std::string d = compareJson(json::parse(actual), json::parse(expected), relative, tolerance, ignored);
  if (d.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << d;
}

}  // namespace fala::test
