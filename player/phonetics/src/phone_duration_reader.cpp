// The paper's timed phonetic transcription (§II): one "phone duration_ms"
// per line; start times are the running sum of the durations from 0.
//
// Comments: a line whose first field starts with '#' is a comment, except a
// line of exactly two fields "# <number>", which is a pause (# is a pause
// label). A field starting with '#' after the duration starts a comment.
#include <cmath>

#include "fala/core/error.h"
#include "fala/core/text.h"

#include "reader_common.h"

namespace fala::phonetics::detail {

Transcription readPhoneDurations(const std::string& utf8, const std::string& name,
                                 const ReadOptions& options) {
  RawTier tier;
  // Integer milliseconds summed as integers stay exact; the sum is kept in ms
  // and each boundary divided once, so times do not drift over long files.
  double clock_ms = 0;
  int lineNo = 0;
  for (const std::string_view line : text::splitLines(utf8)) {
    ++lineNo;
    auto f = text::splitWhitespace(line);
    if (f.empty()) continue;
    const bool pauseLine = f.size() == 2 && f[0] == "#" && parseNumber(f[1]);
    if (f[0].front() == '#' && !pauseLine) continue;
    if (f.size() > 2 && f[2].front() == '#') f.resize(2);
    if (f.size() != 2)
      throw InputError({name, lineNo}, "expected \"phone duration_ms\" (two fields), found " +
                                           std::to_string(f.size()) + " fields: \"" +
                                           std::string(text::trim(line)).substr(0, 60) + "\"");
    const auto duration_ms = parseNumber(f[1]);
    if (!duration_ms)
      throw InputError({name, lineNo},
                       "expected a finite duration in milliseconds, found \"" + std::string(f[1]) + "\"");
    if (*duration_ms <= 0)
      throw InputError({name, lineNo}, "duration " + std::string(f[1]) + " ms of \"" + std::string(f[0]) +
                                           "\": expected a positive duration");
    const double start_ms = clock_ms;
    clock_ms += *duration_ms;
    // A day of speech at most: beyond it the durations are not milliseconds of
    // an utterance, and a short phone after a huge one would vanish in the
    // running sum's rounding (found by fuzz.phone_durations).
    constexpr double kMaxRunningTime_ms = 24.0 * 3600.0 * 1000.0;
    if (!std::isfinite(clock_ms) || clock_ms > kMaxRunningTime_ms || !(clock_ms / 1000.0 > start_ms / 1000.0))
      throw InputError({name, lineNo}, "the running time exceeds 24 hours: durations too large");
    tier.intervals.push_back(RawInterval{std::string(f[0]), start_ms / 1000.0, clock_ms / 1000.0, lineNo});
  }
  if (tier.intervals.empty())
    throw InputError({name, 0}, "no phones: expected one \"phone duration_ms\" per line");
  Transcription out;
  out.sourceFile = name;
  out.phones = assemblePhones(tier, name, options.scheme);
  return out;
}

}  // namespace fala::phonetics::detail
