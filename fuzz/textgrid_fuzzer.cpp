// libFuzzer target for the TextGrid reader (and, behind it, the byte decoder,
// the tokenizer, tier selection and phone assembly). A clean fala::Error is
// the expected outcome for bad input; anything else (a crash, a sanitizer
// report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fala/core/error.h"
#include "fala/phonetics/transcription_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fala::phonetics::ReadOptions options;
  options.format = fala::phonetics::TranscriptionFormat::TextGrid;
  try {
    const auto t = fala::phonetics::parseTranscription(bytes, "fuzz", options);
    // Readers promise contiguous phones with positive durations.
    for (size_t i = 0; i < t.phones.size(); ++i) {
      if (!(t.phones[i].end_s > t.phones[i].start_s)) __builtin_trap();
      if (i > 0 && t.phones[i].start_s != t.phones[i - 1].end_s) __builtin_trap();
    }
  } catch (const fala::Error&) {
  }
  return 0;
}
