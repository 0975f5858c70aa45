// Internal pieces shared by the transcription readers: byte decoding, raw
// intervals as read from a file, and their assembly into a Transcription.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fala/phonetics/transcription_io.h"

namespace fala::phonetics::detail {

/// Bytes (UTF-8 with/without BOM, UTF-16 LE/BE with BOM) → UTF-8 with "\n"
/// line ends. Throws InputError for NUL bytes (UTF-16 without BOM, binary),
/// invalid UTF-8 / UTF-16, naming the line.
std::string decodeText(std::string_view bytes, const std::string& name);

/// A number of a text format: finite, whole token; nullopt otherwise.
std::optional<double> parseNumber(std::string_view token);

/// One labelled interval as written in the source, times in seconds.
struct RawInterval {
  std::string label;
  double start_s = 0;
  double end_s = 0;
  int line = 0;
};

struct RawTier {
  std::vector<RawInterval> intervals;
  std::optional<double> xmin_s, xmax_s;  ///< the tier's declared extent, when the format has one
};

/// Validates (finite, positive length, sorted, not overlapping), resolves
/// labels through the inventory, fills gaps with pauses, merges pauses.
std::vector<Phone> assemblePhones(const RawTier& tier, const std::string& name, AliasScheme scheme);

/// Validates a words tier; drops empty and pause-label intervals.
std::vector<Word> assembleWords(const RawTier& tier, const std::string& name);

Transcription readTextGrid(const std::string& utf8, const std::string& name, const ReadOptions& options);
Transcription readLab(const std::string& utf8, const std::string& name, const ReadOptions& options);
Transcription readPhoneDurations(const std::string& utf8, const std::string& name,
                                 const ReadOptions& options);

}  // namespace fala::phonetics::detail
