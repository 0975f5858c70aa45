#include "toml_reader.h"

#include <cmath>
#include <sstream>

#include "fala/core/text.h"

namespace fala::stimuli::detail {

int lineOf(const toml::node& node) {
  return static_cast<int>(node.source().begin.line);
}

TableReader::TableReader(const toml::table& table, std::string file, std::string path)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {}

std::string TableReader::keyPath(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  return path_ + "." + std::string(key);
}

SourceLocation TableReader::where(std::string_view key) const {
  const toml::node* node = table_.get(key);
  // A key missing from the root belongs to the whole file: line 0.
  return {file_, node ? lineOf(*node) : (path_.empty() ? 0 : line()), keyPath(key)};
}

void TableReader::fail(std::string_view key, const std::string& message) const {
  throw InputError(where(key), message);
}

const toml::node* TableReader::get(std::string_view key) {
  read_.insert(std::string(key));
  return table_.get(key);
}

std::string TableReader::typeName(const toml::node& node) const {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

std::string TableReader::requiredString(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) fail(key, "missing required key (expected a string)");
  if (!node->is_string()) fail(key, "expected a string, found " + typeName(*node));
  std::string value = node->as_string()->get();
  if (text::trim(value).empty()) fail(key, "expected a non-empty string");
  return value;
}

std::string TableReader::optionalString(std::string_view key, std::string fallback) {
  if (!has(key)) {
    read_.insert(std::string(key));
    return fallback;
  }
  return requiredString(key);
}

static std::string choiceList(const std::vector<std::string>& choices) {
  std::string out;
  for (size_t i = 0; i < choices.size(); ++i) out += (i ? ", \"" : "\"") + choices[i] + "\"";
  return out;
}

std::string TableReader::requiredChoice(std::string_view key, const std::vector<std::string>& choices) {
  std::string value = requiredString(key);
  for (const std::string& c : choices)
    if (c == value) return value;
  std::string message = "\"" + value + "\" is not one of " + choiceList(choices);
  // A choice the value abbreviates ("audio" → "audio-only") beats a near spelling.
  std::vector<std::string> close;
  for (const std::string& c : choices)
    if (!value.empty() && c.starts_with(value)) close.push_back(c);
  if (close.empty()) close = text::closeMatches(value, choices, 1, 3);
  if (!close.empty()) message += " (did you mean \"" + close.front() + "\"?)";
  fail(key, message);
}

std::string TableReader::optionalChoice(std::string_view key, const std::vector<std::string>& choices,
                                        std::string fallback) {
  if (!has(key)) {
    read_.insert(std::string(key));
    return fallback;
  }
  return requiredChoice(key, choices);
}

int64_t TableReader::requiredInteger(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) fail(key, "missing required key (expected an integer)");
  if (!node->is_integer()) fail(key, "expected an integer, found " + typeName(*node));
  return node->as_integer()->get();
}

int64_t TableReader::optionalInteger(std::string_view key, int64_t fallback, int64_t min, int64_t max) {
  if (!has(key)) {
    read_.insert(std::string(key));
    return fallback;
  }
  int64_t value = requiredInteger(key);
  if (value < min || value > max)
    fail(key, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " +
                  std::to_string(value));
  return value;
}

static std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double TableReader::optionalNumber(std::string_view key, double fallback, double min, double max) {
  const toml::node* node = get(key);
  if (!node) return fallback;
  double value = 0;
  if (node->is_integer())
    value = static_cast<double>(node->as_integer()->get());
  else if (node->is_floating_point())
    value = node->as_floating_point()->get();
  else
    fail(key, "expected a number, found " + typeName(*node));
  if (!std::isfinite(value) || value < min || value > max)
    fail(key, "expected a number in [" + formatNumber(min) + ", " + formatNumber(max) + "], found " +
                  formatNumber(value));
  return value;
}

bool TableReader::optionalBool(std::string_view key, bool fallback) {
  const toml::node* node = get(key);
  if (!node) return fallback;
  if (!node->is_boolean()) fail(key, "expected true or false, found " + typeName(*node));
  return node->as_boolean()->get();
}

std::vector<double> TableReader::requiredNumberArray(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) fail(key, "missing required key (expected an array of numbers)");
  const toml::array* array = node->as_array();
  if (!array) fail(key, "expected an array of numbers, found " + typeName(*node));
  std::vector<double> out;
  for (const toml::node& element : *array) {
    if (element.is_integer())
      out.push_back(static_cast<double>(element.as_integer()->get()));
    else if (element.is_floating_point() && std::isfinite(element.as_floating_point()->get()))
      out.push_back(element.as_floating_point()->get());
    else
      throw InputError({file_, lineOf(element), keyPath(key) + "[" + std::to_string(out.size()) + "]"},
                       "expected a finite number, found " + typeName(element));
  }
  return out;
}

std::vector<std::string> TableReader::optionalStringArray(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) return {};
  const toml::array* array = node->as_array();
  if (!array) fail(key, "expected an array of strings, found " + typeName(*node));
  std::vector<std::string> out;
  for (const toml::node& element : *array) {
    if (!element.is_string())
      throw InputError({file_, lineOf(element), keyPath(key) + "[" + std::to_string(out.size()) + "]"},
                       "expected a string, found " + typeName(element));
    out.push_back(element.as_string()->get());
  }
  return out;
}

const toml::table* TableReader::optionalTable(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) return nullptr;
  if (!node->is_table()) fail(key, "expected a table ([" + keyPath(key) + "]), found " + typeName(*node));
  return node->as_table();
}

const toml::table& TableReader::requiredTable(std::string_view key) {
  const toml::table* table = optionalTable(key);
  if (!table) fail(key, "missing required table [" + keyPath(key) + "]");
  return *table;
}

std::vector<const toml::table*> TableReader::requiredTableArray(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) fail(key, "missing required array of tables [[" + keyPath(key) + "]]");
  const toml::array* array = node->as_array();
  if (!array) fail(key, "expected an array of tables [[" + keyPath(key) + "]], found " + typeName(*node));
  std::vector<const toml::table*> out;
  for (const toml::node& element : *array) {
    if (!element.is_table())
      throw InputError({file_, lineOf(element), keyPath(key) + "[" + std::to_string(out.size()) + "]"},
                       "expected a table, found " + typeName(element));
    out.push_back(element.as_table());
  }
  if (out.empty()) fail(key, "expected at least one [[" + keyPath(key) + "]] entry");
  return out;
}

void TableReader::rejectUnknownKeys() const {
  std::vector<std::string> known(read_.begin(), read_.end());
  for (auto&& [key, node] : table_) {
    if (read_.count(key.str())) continue;
    std::string message = "unknown key \"" + std::string(key.str()) + "\"";
    auto close = text::closeMatches(key.str(), known, 3, 3);
    if (!close.empty())
      message += " (did you mean \"" + text::join(close, "\", \"") + "\"?)";
    else
      message += "; expected one of: " + text::join(known, ", ");
    throw InputError({file_, static_cast<int>(key.source().begin.line), keyPath(key.str())}, message);
  }
}

}  // namespace fala::stimuli::detail
