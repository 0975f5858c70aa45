// Reads data/articulation/limits.toml (format in the file itself and in
// docs/trajectories.md). Every problem is an InputError naming file:line:key.
#include "fala/motion/articulation_limits.h"

#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/text.h"

namespace fala::motion {
namespace {

std::string shortNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

int lineOf(const toml::node* n) {
  return n ? static_cast<int>(n->source().begin.line) : 0;
}

struct Reader {
  std::string file;
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg) const {
    throw InputError({file, lineOf(n), key}, msg);
  }
  void onlyKeys(const toml::table& t, const std::string& path, const std::set<std::string>& allowed) const {
    for (auto&& [k, v] : t)
      if (!allowed.count(std::string(k.str()))) {
        const std::string key = path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
        fail(&v, key, "unknown key; expected one of: " + text::join({allowed.begin(), allowed.end()}, ", "));
      }
  }
  const toml::table& table(const toml::table& t, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) fail(&t, key, "missing table");
    if (!n->is_table()) fail(n, key, "expected a table");
    return *n->as_table();
  }
  // A finite number in [lo, hi] at t[key].
  double number(const toml::table& t, const std::string& path, const std::string& key, double lo,
                double hi) const {
    const toml::node* n = t.get(key);
    const std::string full = path + "." + key;
    if (!n) fail(&t, full, "missing field");
    if (!n->is_number()) fail(n, full, "expected a number");
    const double v =
        n->is_integer() ? static_cast<double>(n->as_integer()->get()) : n->as_floating_point()->get();
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(n, full, "expected a number in [" + shortNumber(lo) + ", " + shortNumber(hi) + "]");
    return v;
  }
};

}  // namespace

ArticulationLimits ArticulationLimits::load(const std::filesystem::path& path) {
  const Reader r{path.string()};
  toml::table root;
  try {
    root = toml::parse(readFile(path), path.string());
  } catch (const toml::parse_error& e) {
    throw InputError({path.string(), static_cast<int>(e.source().begin.line), ""},
                     std::string(e.description()));
  }
  r.onlyKeys(root, "", {"format", "format_version", "sources", "speed_mm_s", "contact"});
  const toml::node* format = root.get("format");
  if (!format || format->value_or(std::string()) != "fala-articulation-limits")
    r.fail(format ? format : &root, "format", "expected format = \"fala-articulation-limits\"");
  if (root.get("format_version") == nullptr || root.get("format_version")->value_or(int64_t{0}) != 1)
    r.fail(root.get("format_version"), "format_version", "expected format_version = 1");
  ArticulationLimits l;
  l.source = path.string();
  const toml::table& speed = r.table(root, "speed_mm_s");
  r.onlyKeys(speed, "speed_mm_s", {"P1", "P2", "P3", "P4", "aperture"});
  for (int p = 0; p < visemes::kFiducialCount; ++p)
    l.maxSpeed_mm_s[static_cast<size_t>(p)] =
        r.number(speed, "speed_mm_s", "P" + std::to_string(p + 1), 1, 5000);
  l.maxApertureSpeed_mm_s = r.number(speed, "speed_mm_s", "aperture", 1, 5000);
  const toml::table& contact = r.table(root, "contact");
  r.onlyKeys(contact, "contact", {"bilabial_overlap_mm", "onset_offset_s", "release_offset_s"});
  l.bilabialOverlap_mm = r.number(contact, "contact", "bilabial_overlap_mm", 0, 10);
  l.contactOnsetOffset_s = r.number(contact, "contact", "onset_offset_s", -0.05, 0.05);
  l.contactReleaseOffset_s = r.number(contact, "contact", "release_offset_s", -0.05, 0.05);
  return l;
}

const ArticulationLimits& ArticulationLimits::builtin() {
  static const ArticulationLimits limits = load(findDataFile("articulation/limits.toml"));
  return limits;
}

}  // namespace fala::motion
