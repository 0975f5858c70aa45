// A strict reader over one toml++ table: typed getters that throw
// fala::InputError at file:line:key with what was expected, and a final check
// that rejects every key that was not read (with close-match suggestions).
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "fala/core/error.h"

namespace fala::stimuli::detail {

/// 1-based line of a node (0 when toml++ recorded none).
int lineOf(const toml::node& node);

class TableReader {
 public:
  /// `path` is the key path of this table ("" for the root, "study", "items[2]").
  TableReader(const toml::table& table, std::string file, std::string path);

  int line() const { return lineOf(table_); }
  bool has(std::string_view key) const { return table_.contains(key); }
  /// Location of a key (its line when present, the table's otherwise).
  SourceLocation where(std::string_view key) const;
  std::string keyPath(std::string_view key) const;

  std::string requiredString(std::string_view key);
  std::string optionalString(std::string_view key, std::string fallback);
  /// A string that must be one of `choices`.
  std::string optionalChoice(std::string_view key, const std::vector<std::string>& choices,
                             std::string fallback);
  std::string requiredChoice(std::string_view key, const std::vector<std::string>& choices);
  int64_t requiredInteger(std::string_view key);
  int64_t optionalInteger(std::string_view key, int64_t fallback, int64_t min, int64_t max);
  /// Integers are accepted where a float is expected.
  double optionalNumber(std::string_view key, double fallback, double min, double max);
  bool optionalBool(std::string_view key, bool fallback);
  std::vector<double> requiredNumberArray(std::string_view key);
  std::vector<std::string> optionalStringArray(std::string_view key);

  /// A sub-table (nullopt when absent); it must be a table.
  const toml::table* optionalTable(std::string_view key);
  const toml::table& requiredTable(std::string_view key);
  /// An array of tables ([[key]]); each element must be a table.
  std::vector<const toml::table*> requiredTableArray(std::string_view key);

  /// Throws for the first key that was never read, suggesting close matches.
  void rejectUnknownKeys() const;

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

 private:
  const toml::node* get(std::string_view key);
  std::string typeName(const toml::node& node) const;

  const toml::table& table_;
  std::string file_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
};

}  // namespace fala::stimuli::detail
