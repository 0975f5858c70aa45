// Reads and validates a viseme model file (TOML; format in docs/visemes.md).
// Every problem is an InputError naming file:line:col: key and what was
// expected (fala's one TOML reader, core/include/fala/core/toml_reader.h).
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/toml_reader.h"

#include "model_impl.h"

namespace fala::visemes {
namespace {

const std::set<std::string> kKinds = {"consonantal", "vocalic", "rest"};

int lineOf(const toml::node* n) {
  return n ? tomlLine(*n) : 0;
}

/// fala's strict TOML reader (core/toml_reader.h) with the shorthands of this file.
class Reader : public TomlReader {
 public:
  using TomlReader::TomlReader;

  const toml::node& require(const toml::table& t, const std::string& path, std::string_view key) const {
    return TomlReader::require(t, path, key, "a value");
  }
  std::string optString(const toml::table& t, const std::string& path, std::string_view key) const {
    const toml::node* n = t.get(key);
    return n ? string(*n, join(path, key)) : std::string();
  }
  static std::string join(const std::string& path, std::string_view key) { return tomlKeyPath(path, key); }
};

VowelClass requireClass(const Reader& r, const toml::node& n, const std::string& key) {
  const auto c = parseClass(r.string(n, key));
  if (!c) r.fail(&n, key, "expected a vowel context class: \"i\", \"a\" or \"u\"");
  return *c;
}

std::array<double, 12> readTarget(const Reader& r, const toml::node& n, const std::string& key) {
  const auto* a = n.as_array();
  if (!a || a->size() != 12)
    r.fail(&n, key,
           "expected 12 numbers P1x,P1y,P1z,…,P4z (mm from rest)" +
               (a ? ", got " + std::to_string(a->size()) : std::string()));
  std::array<double, 12> v{};
  for (size_t i = 0; i < 12; ++i) v[i] = r.number(*a->get(i), key + "[" + std::to_string(i) + "]");
  return v;
}

// Per-point target instants P1..P4 (§IV: each point has its own zero-velocity instant).
std::array<double, kFiducialCount> readInstants(const Reader& r, const toml::node& n,
                                                const std::string& key) {
  const auto* a = n.as_array();
  if (!a || a->size() != kFiducialCount)
    r.fail(&n, key,
           "expected 4 fractions of the segment, one per point P1..P4" +
               (a ? ", got " + std::to_string(a->size()) + " values" : std::string()));
  std::array<double, kFiducialCount> v{};
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    v[i] = r.number(*a->get(i), k);
    if (v[i] < -1.0 || v[i] > 1.0) r.fail(a->get(i), k, "expected a fraction of the segment in [-1, 1]");
  }
  return v;
}

Viseme::Contact readContact(const Reader& r, const toml::node& n, const std::string& key) {
  const std::string s = r.string(n, key);
  if (s == "none") return Viseme::Contact::None;
  if (s == "bilabial") return Viseme::Contact::Bilabial;
  if (s == "labiodental") return Viseme::Contact::Labiodental;
  r.fail(&n, key, "expected \"none\", \"bilabial\" or \"labiodental\", got \"" + s + "\"");
  return Viseme::Contact::None;
}

std::vector<std::pair<std::string, double>> readDerivedFrom(const Reader& r, const toml::node& n,
                                                            const std::string& key) {
  std::vector<std::pair<std::string, double>> out;
  for (auto&& [k, v] : r.table(n, key)) {
    const double w = r.number(v, key + "." + std::string(k.str()));
    if (w <= 0) r.fail(&v, key + "." + std::string(k.str()), "expected a positive weight");
    out.emplace_back(std::string(k.str()), w);
  }
  return out;
}

Viseme readViseme(const Reader& r, const toml::table& t, const std::string& path) {
  r.onlyKeys(
      t, path,
      {"name", "kind", "target", "instant", "instants", "contact", "provisional", "note", "derived_from"});
  Viseme v;
  v.name = r.string(r.require(t, path, "name"), path + ".name");
  if (v.name.empty()) r.fail(t.get("name"), path + ".name", "expected a non-empty viseme name");
  v.kind = r.string(r.require(t, path, "kind"), path + ".kind");
  if (!kKinds.count(v.kind)) r.fail(t.get("kind"), path + ".kind", "expected consonantal, vocalic or rest");
  v.target = Posture::fromFlat(readTarget(r, r.require(t, path, "target"), path + ".target"));
  const toml::node& inst = r.require(t, path, "instant");
  v.instant = r.number(inst, path + ".instant");
  if (v.instant < -1.0 || v.instant > 1.0)
    r.fail(&inst, path + ".instant", "expected a fraction of the segment in [-1, 1]");
  v.instants.fill(v.instant);
  if (const toml::node* pi = t.get("instants")) v.instants = readInstants(r, *pi, path + ".instants");
  if (const toml::node* c = t.get("contact")) v.contact = readContact(r, *c, path + ".contact");
  v.provisional = r.boolean(r.require(t, path, "provisional"), path + ".provisional");
  v.note = r.optString(t, path, "note");
  if (const toml::node* d = t.get("derived_from"))
    v.derivedFrom = readDerivedFrom(r, *d, path + ".derived_from");
  return v;
}

void readVisemes(const Reader& r, const toml::table& root, VisemeModel::Impl& m) {
  const toml::node& n = r.require(root, "", "visemes");
  const auto* a = n.as_array();
  if (!a || a->empty()) r.fail(&n, "visemes", "expected a non-empty array of [[visemes]] tables");
  for (size_t i = 0; i < a->size(); ++i) {
    const std::string path = "visemes[" + std::to_string(i) + "]";
    Viseme v = readViseme(r, r.table(*a->get(i), path), path);
    if (m.visemeIndex.count(v.name))
      r.fail(a->get(i), path + ".name", "viseme '" + v.name + "' defined twice");
    m.visemeIndex.emplace(v.name, m.visemes.size());
    m.visemes.push_back(std::move(v));
  }
}

/// The viseme a group refers to must exist and be of the group's kind.
void checkVisemeRef(const Reader& r, const VisemeModel::Impl& m, const toml::node* n, const std::string& key,
                    const std::string& name, const std::string& kind) {
  const auto it = m.visemeIndex.find(name);
  if (it == m.visemeIndex.end()) r.fail(n, key, "unknown viseme '" + name + "' (not in [[visemes]])");
  if (m.visemes[it->second].kind != kind)
    r.fail(n, key,
           "viseme '" + name + "' is " + m.visemes[it->second].kind + ", expected a " + kind + " viseme");
}

void readContexts(const Reader& r, const VisemeModel::Impl& m, const toml::node& n, const std::string& path,
                  Group& g) {
  const toml::table& t = r.table(n, path);
  const auto& keys = corpusContextKeys();
  for (auto&& [k, v] : t) {
    const std::string key(k.str()), kp = path + "." + key;
    if (std::find(keys.begin(), keys.end(), key) == keys.end())
      r.fail(&v, kp, "unknown context; expected one of the 12 corpus contexts #_i #_a #_u i_ɪ … u_ʊ");
    const toml::table& c = r.table(v, kp);
    r.onlyKeys(c, kp, {"viseme", "reading", "ocr", "note"});
    const std::string reading = r.string(r.require(c, kp, "reading"), kp + ".reading");
    if (reading != "read" && reading != "garbled" && reading != "reconstructed")
      r.fail(c.get("reading"), kp + ".reading", "expected read, garbled or reconstructed");
    if (reading != "read" && !c.get("note"))
      r.fail(&c, kp + ".note", "missing field: a " + reading + " context must say why");
    g.contexts[key] = r.string(r.require(c, kp, "viseme"), kp + ".viseme");
    checkVisemeRef(r, m, c.get("viseme"), kp + ".viseme", g.contexts[key], "consonantal");
  }
  for (const auto& key : keys)
    if (!g.contexts.count(key))
      r.fail(&t, path + "." + key, "missing corpus context (each of the 12 is needed)");
}

void readExceptions(const Reader& r, const toml::node& n, const std::string& path, Group& g) {
  const auto* a = n.as_array();
  if (!a) r.fail(&n, path, "expected an array of { viseme, left, right } tables");
  for (size_t i = 0; i < a->size(); ++i) {
    const std::string ep = path + "[" + std::to_string(i) + "]";
    const toml::table& e = r.table(*a->get(i), ep);
    r.onlyKeys(e, ep, {"viseme", "left", "right", "note"});
    g.exceptions.push_back({r.string(r.require(e, ep, "viseme"), ep + ".viseme"),
                            r.string(r.require(e, ep, "left"), ep + ".left"),
                            r.string(r.require(e, ep, "right"), ep + ".right"), r.optString(e, ep, "note")});
  }
}

Group readGroup(const Reader& r, const VisemeModel::Impl& m, const std::string& name, const toml::table& t,
                const std::string& path) {
  r.onlyKeys(t, path, {"kind", "phones", "viseme", "contexts", "context_class", "exceptions"});
  Group g;
  g.name = name;
  g.kind = r.string(r.require(t, path, "kind"), path + ".kind");
  if (!kKinds.count(g.kind)) r.fail(t.get("kind"), path + ".kind", "expected consonantal, vocalic or rest");
  g.phones = r.strings(r.require(t, path, "phones"), path + ".phones");
  if (g.phones.empty()) r.fail(t.get("phones"), path + ".phones", "expected at least one phone");
  const toml::node* single = t.get("viseme");
  const toml::node* contexts = t.get("contexts");
  if (g.kind == "consonantal" && (!single == !contexts))
    r.fail(&t, path + ".contexts", "a consonantal group needs exactly one of `viseme` or `contexts`");
  if (g.kind != "consonantal" && !single) r.fail(&t, path + ".viseme", "missing field");
  if (g.kind != "consonantal" && contexts)
    r.fail(contexts, path + ".contexts", "only consonantal groups have contexts");
  if (single) {
    g.viseme = r.string(*single, path + ".viseme");
    checkVisemeRef(r, m, single, path + ".viseme", g.viseme, g.kind);
  }
  if (contexts) readContexts(r, m, *contexts, path + ".contexts", g);
  if (g.kind == "vocalic")
    g.contextClass = requireClass(r, r.require(t, path, "context_class"), path + ".context_class");
  else if (t.get("context_class"))
    r.fail(t.get("context_class"), path + ".context_class", "only vocalic groups have one");
  if (const toml::node* e = t.get("exceptions")) {
    if (g.kind != "vocalic") r.fail(e, path + ".exceptions", "only vocalic groups have exceptions");
    readExceptions(r, *e, path + ".exceptions", g);
    for (const auto& x : g.exceptions) checkVisemeRef(r, m, e, path + ".exceptions", x.viseme, "vocalic");
  }
  return g;
}

void readGroups(const Reader& r, const toml::table& root, VisemeModel::Impl& m) {
  const toml::table& groups = r.table(r.require(root, "", "groups"), "groups");
  // In file order (toml++ iterates keys sorted), so errors name the later duplicate.
  std::vector<std::pair<std::string, const toml::node*>> ordered;
  for (auto&& [k, v] : groups) ordered.emplace_back(std::string(k.str()), &v);
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto& a, const auto& b) { return lineOf(a.second) < lineOf(b.second); });
  std::map<std::string, const toml::node*> where;
  for (const auto& [name, node] : ordered) {
    const toml::node& v = *node;
    const std::string path = "groups." + name;
    Group g = readGroup(r, m, name, r.table(v, path), path);
    for (const auto& phone : g.phones) {
      if (m.groupOfPhone.count(phone))
        r.fail(v.as_table()->get("phones"), path + ".phones",
               "phone [" + phone + "] is already in group '" + m.groups[m.groupOfPhone.at(phone)].name + "'");
      m.groupOfPhone.emplace(phone, m.groups.size());
    }
    where[name] = &v;
    m.groups.push_back(std::move(g));
  }
  // Exceptions name consonantal groups; checked once all groups are known.
  for (const Group& g : m.groups)
    for (const auto& x : g.exceptions)
      for (const std::string& side : {x.leftGroup, x.rightGroup}) {
        const auto it =
            std::find_if(m.groups.begin(), m.groups.end(), [&](const Group& o) { return o.name == side; });
        if (it == m.groups.end() || it->kind != "consonantal")
          r.fail(where[g.name], "groups." + g.name + ".exceptions",
                 "'" + side + "' is not a consonantal group");
      }
}

void readRules(const Reader& r, const toml::table& root, VisemeModel::Impl& m) {
  const toml::table& t = r.table(r.require(root, "", "rules"), "rules");
  r.onlyKeys(t, "rules", {"never_stressed", "isolated_context", "fixed_right_context"});
  for (const auto& p : r.strings(r.require(t, "rules", "never_stressed"), "rules.never_stressed")) {
    const Group* g = m.group(p);
    if (!g || g->kind != "vocalic")
      r.fail(t.get("never_stressed"), "rules.never_stressed",
             "[" + p + "] is not a vocalic phone of any group");
    m.neverStressed.insert(p);
  }
  m.isolatedContext = requireClass(r, r.require(t, "rules", "isolated_context"), "rules.isolated_context");
  if (const toml::node* f = t.get("fixed_right_context")) {
    for (auto&& [k, v] : r.table(*f, "rules.fixed_right_context")) {
      const std::string phone(k.str()), key = "rules.fixed_right_context." + phone;
      const Group* g = m.group(phone);
      if (!g || g->kind != "consonantal") r.fail(&v, key, "[" + phone + "] is not a consonant of any group");
      m.fixedRightContext.emplace(phone, requireClass(r, v, key));
    }
  }
}

void readHeader(const Reader& r, const toml::table& root, VisemeModel::Impl& m) {
  r.onlyKeys(root, "",
             {"format", "format_version", "name", "title", "rest_lip_gap_mm", "sources", "rules", "groups",
              "visemes"});
  if (r.string(r.require(root, "", "format"), "format") != "fala-visemes")
    r.fail(root.get("format"), "format", "expected \"fala-visemes\"");
  if (r.number(r.require(root, "", "format_version"), "format_version") != 1)
    r.fail(root.get("format_version"), "format_version", "expected 1 (the only version this fala reads)");
  m.name = r.string(r.require(root, "", "name"), "name");
  m.title = r.optString(root, "", "title");
  m.restLipGap_mm = r.number(r.require(root, "", "rest_lip_gap_mm"), "rest_lip_gap_mm");
  if (m.restLipGap_mm < 0) r.fail(root.get("rest_lip_gap_mm"), "rest_lip_gap_mm", "expected a gap >= 0 mm");
  r.table(r.require(root, "", "sources"), "sources");
}

/// Every viseme must be reachable from some group (an unreachable one is a typo).
void checkAllUsed(const Reader& r, const toml::table& root, const VisemeModel::Impl& m) {
  std::set<std::string> used;
  for (const Group& g : m.groups) {
    if (!g.viseme.empty()) used.insert(g.viseme);
    for (const auto& [k, v] : g.contexts) used.insert(v);
    for (const auto& x : g.exceptions) used.insert(x.viseme);
  }
  const auto* a = root.get("visemes")->as_array();
  for (size_t i = 0; i < m.visemes.size(); ++i)
    if (!used.count(m.visemes[i].name))
      r.fail(a->get(i)->as_table()->get("name"), "visemes[" + std::to_string(i) + "].name",
             "viseme '" + m.visemes[i].name + "' is not used by any group");
}

/// Viseme::phones: the phones of every group that can choose the viseme.
void fillVisemePhones(VisemeModel::Impl& m) {
  for (const Group& g : m.groups) {
    std::set<std::string> names;
    if (!g.viseme.empty()) names.insert(g.viseme);
    for (const auto& [k, v] : g.contexts) names.insert(v);
    for (const auto& x : g.exceptions) names.insert(x.viseme);
    for (const std::string& n : names) {
      auto& phones = m.visemes[m.visemeIndex.at(n)].phones;
      for (const std::string& p : g.phones)
        if (std::find(phones.begin(), phones.end(), p) == phones.end()) phones.push_back(p);
    }
  }
}

}  // namespace

std::shared_ptr<const VisemeModel::Impl> loadModel(const std::filesystem::path& path) {
  return parseModel(readFile(path), path);
}

std::shared_ptr<const VisemeModel::Impl> parseModel(std::string_view text,
                                                    const std::filesystem::path& path) {
  const Reader r(path.string());
  const toml::table root = parseToml(text, path.string());
  auto m = std::make_shared<VisemeModel::Impl>();
  m->path = path;
  readHeader(r, root, *m);
  readVisemes(r, root, *m);
  readGroups(r, root, *m);
  readRules(r, root, *m);
  checkAllUsed(r, root, *m);
  fillVisemePhones(*m);
  return m;
}

}  // namespace fala::visemes
