// Features of the consonants of the paper's logatomes (§VI: C = [p t k f s ʃ l ʎ ʁ]).
// Place, manner and voicing: the Brazilian Portuguese consonant inventory of
// Cristófaro-Silva (2003, "Fonética e fonologia do português") and the IPA chart;
// the rhotic is the uvular fricative [ʁ] (often devoiced, [χ] in the paper's §III
// notation) and is classed as voiced here as its IPA symbol is.
// Viseme classes are not copied here: they are the consonantal homophene
// groups of the bundled context-dependent viseme model (§IV,
// data/visemes/cdv.toml, [groups.<name>] phones), read from that file; the
// test set uses one consonant of each group, so every consonant of the
// logatomes is its own viseme class.
#include <map>

#include "fala/analysis/confusions.h"
#include "fala/core/files.h"
#include "fala/core/text.h"
#include "fala/core/toml_reader.h"

namespace fala::analysis {

namespace {

/// Phone → name of its consonantal group in data/visemes/cdv.toml. The file
/// is checked in full by the viseme library; here only the groups are read.
const std::map<std::string, std::string>& consonantGroups() {
  static const std::map<std::string, std::string> groups = [] {
    const std::filesystem::path path = findDataFile("visemes/cdv.toml");
    const toml::table model = parseToml(readFile(path), path.string());
    const TomlReader r(path.string());
    std::map<std::string, std::string> out;
    const toml::node* all = model.get("groups");
    if (!all) r.fail(&model, "groups", "missing required table [groups]");
    for (auto&& [name, node] : r.table(*all, "groups")) {
      const std::string key = "groups." + std::string(name.str());
      const toml::table& g = r.table(node, key);
      if (r.string(r.require(g, key, "kind", "a string"), key + ".kind") != "consonantal") continue;
      for (const std::string& phone :
           r.strings(r.require(g, key, "phones", "an array of strings"), key + ".phones"))
        out.emplace(phone, std::string(name.str()));
    }
    return out;
  }();
  return groups;
}

}  // namespace

const std::vector<ConsonantFeatures>& consonantFeatures() {
  static const std::vector<ConsonantFeatures> table = [] {
    std::vector<ConsonantFeatures> t = {
        {"p", "bilabial", "plosive", "voiceless", ""},   {"t", "alveolar", "plosive", "voiceless", ""},
        {"k", "velar", "plosive", "voiceless", ""},      {"f", "labiodental", "fricative", "voiceless", ""},
        {"s", "alveolar", "fricative", "voiceless", ""}, {"ʃ", "postalveolar", "fricative", "voiceless", ""},
        {"l", "alveolar", "lateral", "voiced", ""},      {"ʎ", "palatal", "lateral", "voiced", ""},
        {"ʁ", "uvular", "fricative", "voiced", ""},
    };
    const auto& groups = consonantGroups();
    for (ConsonantFeatures& f : t) {
      const auto it = groups.find(f.consonant);
      if (it == groups.end())
        throw SystemError("data/visemes/cdv.toml: no consonantal group holds [" + f.consonant +
                          "] (the bundled viseme model does not match this fala)");
      f.viseme = it->second;
    }
    return t;
  }();
  return table;
}
std::string featureValue(const std::string& name, const std::string& feature) {
  if (name == "none") return "none";
  if (feature == "item") return name;
  // Only a C V C V logatome in IPA (the same consonant twice) is read: an
  // orthographic id such as "lhalha" or "xaxa" must not pass for [l…] or [x…].
  const auto cps = text::decodeUtf8(name);
  if (!cps || cps->size() != 4 || (*cps)[0] != (*cps)[2]) return "other";
  const std::string c = text::encodeUtf8(cps->substr(0, 1));
  if (feature == "vowel") return text::encodeUtf8(cps->substr(1, 1));
  for (const auto& f : consonantFeatures()) {
    if (f.consonant != c) continue;
    if (feature == "consonant") return c;
    if (feature == "place") return f.place;
    if (feature == "manner") return f.manner;
    if (feature == "voicing") return f.voicing;
    if (feature == "viseme") return f.viseme;
  }
  return "other";
}

}  // namespace fala::analysis
