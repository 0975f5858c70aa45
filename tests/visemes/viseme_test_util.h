// Helpers for the viseme tests: phone sequences from a compact notation.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "fala/core/text.h"
#include "fala/phonetics/phone.h"

namespace fala::visemes::test {

/// "sil ˈp a p ɐ sil" → phones of 0.1 s each; a leading ˈ marks stress.
inline std::vector<phonetics::Phone> phones(std::string_view spec) {
  std::vector<phonetics::Phone> out;
  const std::string_view mark = "ˈ";
  double t = 0;
  int line = 1;
  for (std::string_view w : text::splitWhitespace(spec)) {
    phonetics::Phone p;
    if (w.substr(0, mark.size()) == mark) {
      p.stressed = true;
      w.remove_prefix(mark.size());
    }
    p.ipa = std::string(w);
    p.start_s = t;
    p.end_s = t + 0.1;
    p.sourceLine = line++;
    t += 0.1;
    out.push_back(p);
  }
  return out;
}

}  // namespace fala::visemes::test
