// libFuzzer target for fala's audio reader on bytes in memory: libsndfile's
// virtual I/O (sf_open_virtual) feeding the same header checks and decoding
// as readAudio(). libsndfile itself is the system's (not instrumented); the
// fuzzer finds defects in fala's side: the I/O callbacks, the header checks,
// the frame count and the buffers. A fala::Error is the expected outcome for
// bad input; anything else (a crash, a sanitizer report, another exception)
// is a bug. An accepted file must be a consistent AudioBuffer.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fala/core/error.h"
#include "fala/media/audio.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto audio = fala::media::readAudioFromMemory(std::span<const uint8_t>(data, size), "fuzz.wav");
    if (audio.sampleRate <= 0 || audio.channels <= 0 || audio.frames() <= 0) __builtin_trap();
    const size_t samples = static_cast<size_t>(audio.frames()) * static_cast<size_t>(audio.channels);
    if (audio.isFloat() ? (audio.fp.size() != samples || !audio.pcm.empty())
                        : (audio.pcm.size() != samples || !audio.fp.empty()))
      __builtin_trap();
  } catch (const fala::Error&) {
  }
  return 0;
}
