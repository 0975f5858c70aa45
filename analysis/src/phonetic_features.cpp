// Features of the consonants of the paper's logatomes (§VI: C = [p t k f s ʃ l ʎ ʁ]).
// Place, manner and voicing: the Brazilian Portuguese consonant inventory of
// Cristófaro-Silva (2003, "Fonética e fonologia do português") and the IPA chart;
// the rhotic is the uvular fricative [ʁ] (often devoiced, [χ] in the paper's §III
// notation) and is classed as voiced here as its IPA symbol is.
// Viseme classes: the paper's homophene groups (§III): [p,b,m] [f,v] [t,d,n] [s,z]
// [l] [ʃ,ʒ] [ʎ,ɲ] [k,g] [r] [χ]; the test set uses one consonant of each group,
// so every consonant here is its own viseme class.
#include "fala/analysis/confusions.h"
#include "fala/core/text.h"

namespace fala::analysis {

const std::vector<ConsonantFeatures>& consonantFeatures() {
  static const std::vector<ConsonantFeatures> table = {
      {"p", "bilabial", "plosive", "voiceless", "p_b_m"},
      {"t", "alveolar", "plosive", "voiceless", "t_d_n"},
      {"k", "velar", "plosive", "voiceless", "k_g"},
      {"f", "labiodental", "fricative", "voiceless", "f_v"},
      {"s", "alveolar", "fricative", "voiceless", "s_z"},
      {"ʃ", "postalveolar", "fricative", "voiceless", "ʃ_ʒ"},
      {"l", "alveolar", "lateral", "voiced", "l"},
      {"ʎ", "palatal", "lateral", "voiced", "ʎ_ɲ"},
      {"ʁ", "uvular", "fricative", "voiced", "χ"},
  };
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
