#include "fala/core/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "fala/core/text.h"
#include "fala/core/toml_precheck.h"

namespace fala {

toml::table parseToml(std::string_view text, const std::string& file) {
  checkTomlText(text, file);
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(
        {file, static_cast<int>(e.source().begin.line), "", static_cast<int>(e.source().begin.column)},
        "not valid TOML: " + std::string(e.description()));
  }
}

int tomlLine(const toml::node& node) {
  return static_cast<int>(node.source().begin.line);
}

int tomlColumn(const toml::node& node) {
  return static_cast<int>(node.source().begin.column);
}

std::string tomlKeyPath(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return std::string(path) + "." + std::string(key);
}

std::string tomlTypeName(const toml::node& node) {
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

void rejectUnknownTomlKeys(const toml::table& table, const std::string& file, std::string_view path,
                           const std::vector<std::string>& known) {
  // toml++ iterates keys sorted; the error names the first unknown one in the file.
  const toml::key* first = nullptr;
  auto position = [](const toml::key& k) {
    return std::tuple(k.source().begin.line, k.source().begin.column);
  };
  for (auto&& [key, node] : table)
    if (std::find(known.begin(), known.end(), key.str()) == known.end() &&
        (!first || position(key) < position(*first)))
      first = &key;
  if (!first) return;
  std::string message = "unknown key \"" + std::string(first->str()) + "\"";
  const std::vector<std::string> close = text::closeMatches(first->str(), known, 3, 3);
  if (!close.empty())
    message += " (did you mean \"" + text::join(close, "\", \"") + "\"?)";
  else
    message += "; expected one of: " + text::join(known, ", ");
  throw InputError({file, static_cast<int>(first->source().begin.line), tomlKeyPath(path, first->str()),
                    static_cast<int>(first->source().begin.column)},
                   message);
}

// --- TomlReader --------------------------------------------------------------

SourceLocation TomlReader::where(const toml::node* node, std::string key) const {
  if (!node) return {file_, 0, std::move(key)};
  return {file_, tomlLine(*node), std::move(key), tomlColumn(*node)};
}

void TomlReader::fail(const toml::node* node, const std::string& key, const std::string& message) const {
  throw InputError(where(node, key), message);
}

const toml::node& TomlReader::require(const toml::table& table, std::string_view path, std::string_view key,
                                      std::string_view expected) const {
  const toml::node* node = table.get(key);
  if (!node)
    fail(&table, tomlKeyPath(path, key), "missing required key (expected " + std::string(expected) + ")");
  return *node;
}

std::string TomlReader::string(const toml::node& node, const std::string& key) const {
  const auto* s = node.as_string();
  if (!s) fail(&node, key, "expected a string, found " + tomlTypeName(node));
  return s->get();
}

double TomlReader::number(const toml::node& node, const std::string& key) const {
  if (!node.is_number()) fail(&node, key, "expected a number, found " + tomlTypeName(node));
  const double v =
      node.is_integer() ? static_cast<double>(node.as_integer()->get()) : node.as_floating_point()->get();
  if (!std::isfinite(v)) fail(&node, key, "expected a finite number");
  return v;
}

bool TomlReader::boolean(const toml::node& node, const std::string& key) const {
  const auto* b = node.as_boolean();
  if (!b) fail(&node, key, "expected true or false, found " + tomlTypeName(node));
  return b->get();
}

const toml::table& TomlReader::table(const toml::node& node, const std::string& key) const {
  const auto* t = node.as_table();
  if (!t) fail(&node, key, "expected a table, found " + tomlTypeName(node));
  return *t;
}

const toml::array& TomlReader::array(const toml::node& node, const std::string& key) const {
  const auto* a = node.as_array();
  if (!a) fail(&node, key, "expected an array, found " + tomlTypeName(node));
  return *a;
}

std::vector<std::string> TomlReader::strings(const toml::node& node, const std::string& key) const {
  const auto* a = node.as_array();
  if (!a) fail(&node, key, "expected an array of strings, found " + tomlTypeName(node));
  std::vector<std::string> out;
  for (size_t i = 0; i < a->size(); ++i)
    out.push_back(string(*a->get(i), key + "[" + std::to_string(i) + "]"));
  return out;
}

void TomlReader::onlyKeys(const toml::table& table, std::string_view path,
                          const std::vector<std::string>& known) const {
  rejectUnknownTomlKeys(table, file_, path, known);
}

// --- TomlTableReader ---------------------------------------------------------

TomlTableReader::TomlTableReader(const toml::table& table, std::string file, std::string path)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {}

SourceLocation TomlTableReader::where(std::string_view key) const {
  if (const toml::node* node = table_.get(key))
    return {file_, tomlLine(*node), keyPath(key), tomlColumn(*node)};
  // A key missing from the root belongs to the whole file: line 0.
  if (path_.empty()) return {file_, 0, keyPath(key)};
  return {file_, line(), keyPath(key), tomlColumn(table_)};
}

void TomlTableReader::fail(std::string_view key, const std::string& message) const {
  throw InputError(where(key), message);
}

void TomlTableReader::missing(std::string_view key, const std::string& expected) const {
  std::string message = "missing required key (expected " + expected + ")";
  // A key of the table not read yet and close to the missing one may be it, misspelt.
  std::vector<std::string> others;
  for (auto&& [k, node] : table_)
    if (!read_.count(k.str())) others.emplace_back(k.str());
  const std::vector<std::string> close = text::closeMatches(key, others, 1, 2);
  if (!close.empty())
    message += "; is \"" + close.front() + "\" (line " +
               std::to_string(tomlLine(*table_.get(close.front()))) + ") a misspelling of it?";
  fail(key, message);
}

const toml::node* TomlTableReader::get(std::string_view key) {
  read_.insert(std::string(key));
  return table_.get(key);
}

std::string TomlTableReader::requiredString(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) missing(key, "a string");
  if (!node->is_string()) fail(key, "expected a string, found " + tomlTypeName(*node));
  std::string value = node->as_string()->get();
  if (text::trim(value).empty()) fail(key, "expected a non-empty string");
  return value;
}

std::string TomlTableReader::optionalString(std::string_view key, std::string fallback) {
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

std::string TomlTableReader::requiredChoice(std::string_view key, const std::vector<std::string>& choices) {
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

std::string TomlTableReader::optionalChoice(std::string_view key, const std::vector<std::string>& choices,
                                            std::string fallback) {
  if (!has(key)) {
    read_.insert(std::string(key));
    return fallback;
  }
  return requiredChoice(key, choices);
}

int64_t TomlTableReader::requiredInteger(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) missing(key, "an integer");
  if (!node->is_integer()) fail(key, "expected an integer, found " + tomlTypeName(*node));
  return node->as_integer()->get();
}

int64_t TomlTableReader::optionalInteger(std::string_view key, int64_t fallback, int64_t min, int64_t max) {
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

double TomlTableReader::checkedNumber(std::string_view key, const toml::node& node, double min,
                                      double max) const {
  double value = 0;
  if (node.is_integer())
    value = static_cast<double>(node.as_integer()->get());
  else if (node.is_floating_point())
    value = node.as_floating_point()->get();
  else
    fail(key, "expected a number, found " + tomlTypeName(node));
  if (!std::isfinite(value) || value < min || value > max)
    fail(key, "expected a number in [" + formatNumber(min) + ", " + formatNumber(max) + "], found " +
                  formatNumber(value));
  return value;
}

double TomlTableReader::optionalNumber(std::string_view key, double fallback, double min, double max) {
  const toml::node* node = get(key);
  return node ? checkedNumber(key, *node, min, max) : fallback;
}

double TomlTableReader::requiredNumber(std::string_view key, double min, double max) {
  const toml::node* node = get(key);
  if (!node) missing(key, "a number in [" + formatNumber(min) + ", " + formatNumber(max) + "]");
  return checkedNumber(key, *node, min, max);
}

bool TomlTableReader::optionalBool(std::string_view key, bool fallback) {
  const toml::node* node = get(key);
  if (!node) return fallback;
  if (!node->is_boolean()) fail(key, "expected true or false, found " + tomlTypeName(*node));
  return node->as_boolean()->get();
}

std::vector<double> TomlTableReader::requiredNumberArray(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) missing(key, "an array of numbers");
  const toml::array* array = node->as_array();
  if (!array) fail(key, "expected an array of numbers, found " + tomlTypeName(*node));
  std::vector<double> out;
  for (const toml::node& element : *array) {
    if (element.is_integer())
      out.push_back(static_cast<double>(element.as_integer()->get()));
    else if (element.is_floating_point() && std::isfinite(element.as_floating_point()->get()))
      out.push_back(element.as_floating_point()->get());
    else
      throw InputError({file_, tomlLine(element), keyPath(key) + "[" + std::to_string(out.size()) + "]",
                        tomlColumn(element)},
                       "expected a finite number, found " + tomlTypeName(element));
  }
  return out;
}

std::vector<std::string> TomlTableReader::optionalStringArray(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) return {};
  const toml::array* array = node->as_array();
  if (!array) fail(key, "expected an array of strings, found " + tomlTypeName(*node));
  std::vector<std::string> out;
  for (const toml::node& element : *array) {
    if (!element.is_string())
      throw InputError({file_, tomlLine(element), keyPath(key) + "[" + std::to_string(out.size()) + "]",
                        tomlColumn(element)},
                       "expected a string, found " + tomlTypeName(element));
    out.push_back(element.as_string()->get());
  }
  return out;
}

const toml::table* TomlTableReader::optionalTable(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) return nullptr;
  if (!node->is_table()) fail(key, "expected a table ([" + keyPath(key) + "]), found " + tomlTypeName(*node));
  return node->as_table();
}

const toml::table& TomlTableReader::requiredTable(std::string_view key) {
  const toml::table* table = optionalTable(key);
  if (!table) fail(key, "missing required table [" + keyPath(key) + "]");
  return *table;
}

std::vector<const toml::table*> TomlTableReader::requiredTableArray(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) fail(key, "missing required array of tables [[" + keyPath(key) + "]]");
  const toml::array* array = node->as_array();
  if (!array) fail(key, "expected an array of tables [[" + keyPath(key) + "]], found " + tomlTypeName(*node));
  std::vector<const toml::table*> out;
  for (const toml::node& element : *array) {
    if (!element.is_table())
      throw InputError({file_, tomlLine(element), keyPath(key) + "[" + std::to_string(out.size()) + "]",
                        tomlColumn(element)},
                       "expected a table, found " + tomlTypeName(element));
    out.push_back(element.as_table());
  }
  if (out.empty()) fail(key, "expected at least one [[" + keyPath(key) + "]] entry");
  return out;
}

void TomlTableReader::rejectUnknownKeys() const {
  rejectUnknownTomlKeys(table_, file_, path_, std::vector<std::string>(read_.begin(), read_.end()));
}

}  // namespace fala
