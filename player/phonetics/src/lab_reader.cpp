// HTK / Montreal Forced Aligner .lab reader: "start end label" per line.
//
// Units: HTK writes integer times in 100 ns units; some tools write seconds.
// Rule (docs/phonetics.md): the file is in seconds when any time has a
// decimal point or exponent, or when the largest time is below 1000 (0.1 ms
// in 100 ns units, too short for any utterance); otherwise 100 ns units.
// Fields after the label (HTK scores, auxiliary labels) are ignored.
#include <algorithm>

#include "fala/core/error.h"
#include "fala/core/text.h"

#include "reader_common.h"

namespace fala::phonetics::detail {
namespace {

constexpr double kHtkUnit_s = 1e-7;          // HTK time unit: 100 ns
constexpr double kSecondsBelowUnits = 1000;  // see the rule above

struct LabLine {
  std::string_view start, end, label;
  double start_v = 0, end_v = 0;
  int line = 0;
};

bool looksDecimal(std::string_view t) {
  return t.find_first_of(".eE") != std::string_view::npos;
}

double number(std::string_view token, const char* what, const std::string& name, int line) {
  if (auto v = parseNumber(token)) return *v;
  const bool nonFinite =
      token.find("nan") != std::string_view::npos || token.find("inf") != std::string_view::npos ||
      token.find("NaN") != std::string_view::npos || token.find("Inf") != std::string_view::npos;
  throw InputError({name, line},
                   std::string(nonFinite ? "expected a finite " : "expected a number for the ") + what +
                       " time, found \"" + std::string(token) + "\"");
}

}  // namespace

Transcription readLab(const std::string& utf8, const std::string& name, const ReadOptions& options) {
  std::vector<LabLine> lines;
  int lineNo = 0;
  for (const std::string_view line : text::splitLines(utf8)) {
    ++lineNo;
    const auto f = text::splitWhitespace(line);
    if (f.empty()) continue;
    const bool firstIsNumber = parseNumber(f[0]).has_value();
    if (!firstIsNumber && lines.empty())
      throw InputError({name, lineNo},
                       "this .lab has no times (\"" + std::string(text::trim(line)).substr(0, 40) +
                           "\"): it looks like an MFA words-only .lab (the input transcript of an "
                           "aligner); expected timed phones \"start end label\": align it first and "
                           "read the aligner's TextGrid");
    if (f.size() < 2)
      throw InputError({name, lineNo},
                       "expected \"start end label\", found one field \"" + std::string(f[0]) + "\"");
    LabLine l{f[0], f[1], f.size() >= 3 ? f[2] : std::string_view{}, 0, 0, lineNo};
    l.start_v = number(l.start, "start", name, lineNo);
    l.end_v = number(l.end, "end", name, lineNo);
    lines.push_back(l);
  }
  if (lines.empty()) throw InputError({name, 0}, "no labelled lines: expected \"start end label\" per line");
  double maxTime = 0;
  bool decimal = false;
  for (const auto& l : lines) {
    maxTime = std::max({maxTime, l.start_v, l.end_v});
    decimal = decimal || looksDecimal(l.start) || looksDecimal(l.end);
  }
  const double scale = decimal || maxTime < kSecondsBelowUnits ? 1.0 : kHtkUnit_s;
  RawTier tier;
  for (const auto& l : lines)
    tier.intervals.push_back(RawInterval{std::string(l.label), l.start_v * scale, l.end_v * scale, l.line});
  Transcription out;
  out.sourceFile = name;
  out.phones = assemblePhones(tier, name, options.scheme);
  return out;
}

}  // namespace fala::phonetics::detail
