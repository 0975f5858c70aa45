// Readers and writers of timed transcriptions.
//
//   Praat TextGrid   long and short text formats; UTF-8 / UTF-16 (BOM); CRLF;
//                    interval and point tiers; phone tier by name
//   HTK / MFA .lab   "start end label" in 100 ns units, or in seconds
//   phone-duration   the paper's text: one "phone duration_ms" per line
//
// Every error is an InputError naming file:line and the problem.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "fala/phonetics/inventory.h"
#include "fala/phonetics/phone.h"

namespace fala::phonetics {

enum class TranscriptionFormat { Auto, TextGrid, Lab, PhoneDurations };

struct ReadOptions {
  TranscriptionFormat format = TranscriptionFormat::Auto;  ///< Auto: by extension, then content
  /// TextGrid tier holding the phones; empty = the first tier named
  /// phones/phone/segments (case-insensitive), else the only interval tier.
  std::string phoneTier;
  /// TextGrid tier holding the words; empty = first named words/word/orthography.
  std::string wordTier;
  /// How non-IPA labels are read (Any: precedence IPA > X-SAMPA > SAMPA-PT > espeak-ng).
  AliasScheme scheme = AliasScheme::Any;
};

/// The format readTranscription() would use for this file name and content.
TranscriptionFormat detectFormat(const std::filesystem::path& name, std::string_view utf8Text);

/// Reads a file in any supported format.
Transcription readTranscription(const std::filesystem::path& path, const ReadOptions& options = {});

/// Parses bytes already in memory; `name` is used in error messages.
Transcription parseTranscription(std::string_view bytes, const std::string& name,
                                 const ReadOptions& options = {});

/// Long-format TextGrid text with a "phones" tier (IPA labels, pauses as "")
/// and a "words" tier when the transcription has words.
std::string formatTextGrid(const Transcription& transcription);

/// formatTextGrid(), written atomically.
void writeTextGrid(const Transcription& transcription, const std::filesystem::path& path);

}  // namespace fala::phonetics
