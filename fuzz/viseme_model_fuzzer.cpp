// libFuzzer target for the viseme-model file reader (TOML through toml++,
// then the visemes, homophene groups and context rules of docs/visemes.md).
// An accepted model is then used to assign visemes to a fixed phrase, which
// runs its context rules. A fala::Error is the expected outcome for bad
// input; anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fala/core/error.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/visemes/viseme.h"

namespace {

// "Eu falo papa, lhalha" in the paper's phone-duration text: stressed and
// unstressed vowels, pauses and consonants of several homophene groups.
constexpr std::string_view kPhrase =
    "_ 100\ne 80\nw 60\nf 90\nˈa 120\nl 70\nʊ 80\np 90\nˈa 120\np 80\nɐ 90\n_ 50\nʎ 90\nˈa 120\nʎ 80\nɐ "
    "90\n_ 100\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fala::phonetics::Transcription phrase = [] {
    fala::phonetics::ReadOptions options;
    options.format = fala::phonetics::TranscriptionFormat::PhoneDurations;
    return fala::phonetics::parseTranscription(kPhrase, "phrase", options);
  }();
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = fala::visemes::VisemeModel::parse(bytes, "fuzz.toml");
    fala::visemes::assignVisemes(phrase, model);
  } catch (const fala::Error&) {
  }
  return 0;
}
