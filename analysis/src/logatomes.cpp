#include "fala/analysis/logatomes.h"

namespace fala::analysis {

const std::vector<Logatome>& paperLogatomes() {
  static const std::vector<Logatome> items = [] {
    // §VI: C = [p,t,k,f,s,ʃ,l,ʎ,ʁ]; V1 = [i,a,u]; V2 the reduced vowel of V1 ([pipɪ], [papɐ], [pupʊ]).
    const char* consonants[] = {"p", "t", "k", "f", "s", "ʃ", "l", "ʎ", "ʁ"};
    const char* v1[] = {"i", "a", "u"};
    const char* v2[] = {"ɪ", "ɐ", "ʊ"};
    std::vector<Logatome> out;
    for (const char* c : consonants)
      for (int v = 0; v < 3; ++v) out.push_back({std::string(c) + v1[v] + c + v2[v], c, v1[v]});
    return out;
  }();
  return items;
}

}  // namespace fala::analysis
