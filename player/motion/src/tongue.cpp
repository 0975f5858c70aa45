// The tongue's track (tongue.h) and the reader of data/articulation/tongue.toml.
#include "fala/motion/tongue.h"

#include <algorithm>
#include <cmath>

#include <toml++/toml.h>

#include "fala/core/error.h"
#include "fala/core/files.h"

namespace fala::motion {
namespace {

int lineOf(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

TonguePose readPose(const toml::node& node, const std::string& file, const std::string& key) {
  const toml::array* a = node.as_array();
  if (!a || a->size() != 4)
    throw InputError({file, lineOf(node), key},
                     "expected 4 numbers [tip_up, tip_forward, body_up, body_forward]");
  TonguePose pose{};
  for (size_t i = 0; i < 4; ++i) {
    const std::optional<double> v = (*a)[i].value<double>();
    if (!v || !std::isfinite(*v) || std::abs(*v) > 30.0)
      throw InputError({file, lineOf(node), key}, "expected numbers in [-30, 30] mm");
    pose[i] = *v;
  }
  return pose;
}

}  // namespace

TongueTargets TongueTargets::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError({file, static_cast<int>(e.source().begin.line), ""}, std::string(e.description()));
  }
  TongueTargets t;
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (key == "provisional") {
      if (!v.is_boolean()) throw InputError({file, lineOf(v), key}, "expected true or false");
    } else if (key != "targets") {
      throw InputError({file, lineOf(v), key}, "unknown key; expected one of: provisional, targets");
    }
  }
  const toml::table* targets = root["targets"].as_table();
  if (!targets) throw InputError({file, 0, "targets"}, "missing table [targets]");
  for (auto&& [k, v] : *targets)
    t.targets_[std::string(k.str())] = readPose(v, file, "targets." + std::string(k.str()));
  if (!t.targets_.count("rest")) throw InputError({file, 0, "targets.rest"}, "missing the rest target");
  return t;
}

const TongueTargets& TongueTargets::builtin() {
  static const TongueTargets t = load(findDataFile("articulation/tongue.toml"));
  return t;
}

std::string tongueGroup(std::string_view viseme) {
  size_t n = viseme.size();
  while (n > 1 && viseme[n - 1] >= '0' && viseme[n - 1] <= '9') --n;
  return std::string(viseme.substr(0, n));
}

TonguePose TongueTargets::forViseme(std::string_view viseme) const {
  auto it = targets_.find(tongueGroup(viseme));
  return it != targets_.end() ? it->second : targets_.at("rest");
}

std::vector<TongueKnot> tongueKnots(const visemes::VisemeTrack& track, const TongueTargets& targets) {
  std::vector<TongueKnot> knots;
  knots.reserve(track.size());
  for (const visemes::VisemeSegment& s : track) {
    if (!knots.empty() && !(s.target_s > knots.back().t_s)) continue;
    knots.push_back({s.target_s, targets.forViseme(s.viseme)});
  }
  return knots;
}

TonguePose tongueAt(const std::vector<TongueKnot>& knots, double t_s) {
  if (knots.empty()) return {};
  if (t_s <= knots.front().t_s) return knots.front().pose;
  if (t_s >= knots.back().t_s) return knots.back().pose;
  auto hi = std::upper_bound(knots.begin(), knots.end(), t_s,
                             [](double t, const TongueKnot& k) { return t < k.t_s; });
  const TongueKnot& b = *hi;
  const TongueKnot& a = *(hi - 1);
  const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  const double h = u * u * (3.0 - 2.0 * u);  // Hermite basis with zero end slopes
  TonguePose p{};
  for (size_t i = 0; i < p.size(); ++i) p[i] = a.pose[i] + h * (b.pose[i] - a.pose[i]);
  return p;
}

}  // namespace fala::motion
