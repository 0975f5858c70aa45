// A deterministic synthetic "speech-like" signal for a timed transcription:
// a stand-in for a recording where fala has none (the bundled demo utterance,
// the benchmarks). It is NOT speech: voiced phones are a harmonic series with
// a falling pitch, shaped by a crude two-formant envelope per vowel quality;
// fricatives are seeded noise; plosives are a silent closure ending in a short
// noise burst; pauses are digital silence. Its only purpose is an audio track
// whose energy follows the phone tier, so that clips can be checked by ear
// and by eye against the face.
#pragma once

#include "fala/media/audio.h"
#include "fala/phonetics/phone.h"

namespace fala::compose {

struct SpeechLikeOptions {
  int sampleRate = 22050;     ///< Hz (espeak-ng's native rate)
  double f0Start_hz = 125.0;  ///< pitch at the start of the utterance
  double f0End_hz = 95.0;     ///< pitch at its end (a declarative declination)
  double peak = 0.5;          ///< peak amplitude of a vowel, full scale 1
  double edgeRamp_s = 0.008;  ///< raised-cosine fade at every phone boundary
};

/// Mono 16-bit audio of exactly round(transcription.end_s() × rate) samples.
/// Deterministic: the same transcription and options give the same samples.
media::AudioBuffer speechLike(const phonetics::Transcription& transcription,
                              const SpeechLikeOptions& options = {});

}  // namespace fala::compose
