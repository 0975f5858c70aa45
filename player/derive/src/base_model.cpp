#include "base_model.h"

#include <algorithm>

#include <toml++/toml.h>

#include "fala/core/files.h"

namespace fala::derive {
namespace {

std::vector<std::string> strings(const toml::node* n) {
  std::vector<std::string> out;
  if (const auto* a = n ? n->as_array() : nullptr)
    for (const auto& e : *a)
      if (const auto* s = e.as_string()) out.push_back(s->get());
  return out;
}

std::string str(const toml::node* n) {
  const auto* s = n ? n->as_string() : nullptr;
  return s ? s->get() : std::string();
}

}  // namespace

BaseModel readBaseModel(const std::filesystem::path& path) {
  const toml::table root = toml::parse(readFile(path), path.string());
  BaseModel m;
  m.path = path;
  m.name = str(root.get("name"));
  m.restLipGap_mm = root["rest_lip_gap_mm"].value_or(0.0);
  std::vector<std::pair<int, BaseGroup>> ordered;
  if (const auto* groups = root.get_as<toml::table>("groups")) {
    for (auto&& [k, v] : *groups) {
      const auto* t = v.as_table();
      if (!t) continue;
      BaseGroup g;
      g.name = std::string(k.str());
      g.kind = str(t->get("kind"));
      g.phones = strings(t->get("phones"));
      g.viseme = str(t->get("viseme"));
      g.contextClass = str(t->get("context_class"));
      if (const auto* c = t->get_as<toml::table>("contexts"))
        for (auto&& [ck, cv] : *c)
          if (const auto* ct = cv.as_table()) g.contexts[std::string(ck.str())] = str(ct->get("viseme"));
      if (const auto* e = t->get_as<toml::array>("exceptions"))
        for (const auto& x : *e)
          if (const auto* xt = x.as_table())
            g.exceptions.push_back({str(xt->get("viseme")), str(xt->get("left")), str(xt->get("right"))});
      ordered.emplace_back(static_cast<int>(v.source().begin.line), std::move(g));
    }
  }
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [line, g] : ordered) m.groups.push_back(std::move(g));
  if (const auto* rules = root.get_as<toml::table>("rules")) {
    m.neverStressed = strings(rules->get("never_stressed"));
    m.isolatedContext = str(rules->get("isolated_context"));
    if (const auto* f = rules->get_as<toml::table>("fixed_right_context"))
      for (auto&& [k, v] : *f) m.fixedRightContext.emplace_back(std::string(k.str()), str(&v));
  }
  return m;
}

}  // namespace fala::derive
