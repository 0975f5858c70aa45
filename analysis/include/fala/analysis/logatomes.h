// The paper's 27 test logatomes 'C V1 C V2 (§VI): C = [p t k f s ʃ l ʎ ʁ],
// V1 = [i a u] with the matching unstressed V2 = [ɪ ɐ ʊ] ([pipɪ], [papɐ], [pupʊ] …).
#pragma once

#include <string>
#include <vector>

namespace fala::analysis {

struct Logatome {
  std::string name;       ///< UTF-8 IPA, e.g. "papɐ"
  std::string consonant;  ///< "p", "ʃ", …
  std::string vowel;      ///< stressed V1: "i", "a" or "u"
};

/// The 27 logatomes in consonant-major order (p i, p a, p u, t i, …).
const std::vector<Logatome>& paperLogatomes();

/// The response that means "none of the above" (NDA, §VI).
inline constexpr const char* kNoneResponse = "none";

/// Chance level of a 28-alternative forced choice (27 logatomes + "none").
inline constexpr double kChance28 = 1.0 / 28.0;

}  // namespace fala::analysis
