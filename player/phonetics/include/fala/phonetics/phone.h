// Phones and timed transcriptions, the input of the whole talking-head pipeline.
//
// Phones are IPA (Unicode, NFC) inside fala; aliases (X-SAMPA, SAMPA-PT,
// espeak-ng pt-br mnemonics) are mapped to IPA by the Inventory at the edges.
// Times are seconds from the start of the audio (DESIGN.md "Time").
#pragma once

#include <string>
#include <vector>

namespace fala::phonetics {

/// The canonical label of a pause (silence, short pause, breath). Readers map
/// every pause label (`sil`, `sp`, `<p:>`, `#`, empty intervals …) to it.
inline constexpr const char* kPause = "sil";

/// One timed phone.
struct Phone {
  std::string ipa;        ///< canonical IPA symbol from the Inventory, or kPause
  double start_s = 0;     ///< onset, seconds
  double end_s = 0;       ///< offset, seconds (> start_s)
  bool stressed = false;  ///< carried a stress mark (ˈ) in the source
  int sourceLine = 0;     ///< line in the source file (0 = not from a file)

  bool isPause() const { return ipa == kPause; }
  double duration_s() const { return end_s - start_s; }
};

/// One timed word (orthographic or phonemic label of a words tier).
struct Word {
  std::string text;
  double start_s = 0;
  double end_s = 0;
};

/// A timed phonetic transcription: phones cover [phones.front().start_s,
/// phones.back().end_s] without gaps or overlaps (readers fill gaps with pauses).
struct Transcription {
  std::vector<Phone> phones;
  std::vector<Word> words;  ///< empty when the source had no words tier
  std::string sourceFile;   ///< for messages

  double start_s() const { return phones.empty() ? 0.0 : phones.front().start_s; }
  double end_s() const { return phones.empty() ? 0.0 : phones.back().end_s; }
};

}  // namespace fala::phonetics
