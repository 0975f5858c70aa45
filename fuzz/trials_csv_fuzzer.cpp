// libFuzzer target for the analysis trials CSV reader (RFC 4180 records, the
// header's columns, every field of every row). A fala::Error is the expected
// outcome for bad input; anything else (a crash, a sanitizer report, another
// exception) is a bug. Accepted trials must carry what trials.h requires.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fala/analysis/trials.h"
#include "fala/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto set = fala::analysis::parseTrialsCsv(text, "fuzz.csv");
    for (const auto& t : set.trials) {
      if (t.subject.empty() || t.condition.empty() || t.item.empty()) __builtin_trap();
      if (!std::isfinite(t.snr_db)) __builtin_trap();
      if (t.rt_ms && !std::isfinite(*t.rt_ms)) __builtin_trap();
      if (set.hasResponse && t.response.empty()) __builtin_trap();
    }
  } catch (const fala::Error&) {
  }
  return 0;
}
