// libFuzzer target for the phone-duration reader (the paper's "phone duration_ms"
// lines; behind it the byte decoder and phone assembly). A clean fala::Error is
// the expected outcome for bad input; anything else (a crash, a sanitizer
// report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fala/core/error.h"
#include "fala/phonetics/transcription_io.h"

#include "transcription_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fala::phonetics::ReadOptions options;
  options.format = fala::phonetics::TranscriptionFormat::PhoneDurations;
  try {
    fala::fuzz::checkTranscription(fala::phonetics::parseTranscription(bytes, "fuzz", options));
  } catch (const fala::Error&) {
  }
  return 0;
}
