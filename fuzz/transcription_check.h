// What every transcription reader promises on success, checked by the
// reader fuzzers: phones are contiguous and each lasts a positive, finite time.
#pragma once

#include <cmath>
#include <cstddef>

#include "fala/phonetics/phone.h"

namespace fala::fuzz {

inline void checkTranscription(const phonetics::Transcription& t) {
  for (size_t i = 0; i < t.phones.size(); ++i) {
    if (!std::isfinite(t.phones[i].start_s) || !std::isfinite(t.phones[i].end_s)) __builtin_trap();
    if (!(t.phones[i].end_s > t.phones[i].start_s)) __builtin_trap();
    if (i > 0 && t.phones[i].start_s != t.phones[i - 1].end_s) __builtin_trap();
  }
}

}  // namespace fala::fuzz
