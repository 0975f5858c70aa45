// libFuzzer target for the study protocol loader (TOML through toml++, then
// fala's validation of every table, IPA transcriptions, SNRs and naming).
// A fala::Error is the expected outcome for bad input; anything else (a
// crash, a sanitizer report, another exception) is a bug. An accepted
// protocol must keep the promises protocol.h makes about it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fala/core/error.h"
#include "fala/stimuli/protocol.h"

namespace {

bool plainId(const std::string& id) {
  if (id.empty()) return false;
  for (char c : id)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-'))
      return false;
  return true;
}

void check(const fala::stimuli::Protocol& p) {
  for (const auto& item : p.items)
    if (!plainId(item.id)) __builtin_trap();
  for (const auto& c : p.conditions)
    if (!plainId(c.id)) __builtin_trap();
  for (double snr : p.noise.snrs_db)
    if (!std::isfinite(snr)) __builtin_trap();
  // File names of every stimulus (bounded: a valid protocol may list many).
  if (p.items.size() * p.noise.snrs_db.size() * p.conditions.size() > 20000) return;
  for (const auto& item : p.items)
    for (double snr : p.noise.snrs_db)
      for (const auto& c : p.conditions)
        if (fala::stimuli::stimulusFileName(p, item, snr, c).empty()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    check(fala::stimuli::parseProtocol(bytes, "fuzz.toml", "fuzz-protocol-folder"));
  } catch (const fala::Error&) {
  }
  return 0;
}
