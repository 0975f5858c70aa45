// The logatome segment of a carrier-phrase recording: the stretch over which
// the SNR is defined and measured (§VI: "measured in the logatome segment").
#pragma once

#include <cstdint>
#include <string>

#include "fala/phonetics/phone.h"
#include "fala/stimuli/protocol.h"

namespace fala::stimuli {

/// A stretch of audio: samples [start, end) of its clip, and the same in seconds.
struct Segment {
  int64_t start = 0;
  int64_t end = 0;
  double start_s = 0;
  double end_s = 0;
  int64_t length() const { return end - start; }
  bool empty() const { return end <= start; }
};

struct PhraseSegments {
  Segment logatome;  ///< the item's word
  Segment carrier;   ///< the words before it (empty when none)
};

/// Finds the logatome in a transcription's words tier and returns its boundaries
/// in samples at `sampleRate` (rounded to the nearest sample, clamped to
/// [0, frames]). Rule Last: the last non-empty word. Rule Match: the word whose
/// label equals the item id, its orthography or its transcription (stress and
/// case ignored). The carrier is every word before it. InputError naming
/// `transcription.sourceFile` when there is no words tier, no matching word, or
/// the logatome lies outside the audio.
PhraseSegments findPhraseSegments(const phonetics::Transcription& transcription, const Item& item,
                                  LogatomeWordRule rule, int sampleRate, int64_t frames);

/// Seconds → nearest sample index, clamped to [0, frames].
int64_t secondsToSample(double t_s, int sampleRate, int64_t frames);

}  // namespace fala::stimuli
