// The noisy audio of a whole stimulus set: clean speech per item (TTS or
// recordings) → one mix per item × SNR with one global gain (docs/stimuli.md).
// The audio of an item × SNR is the same in every condition; conditions only
// add pictures to it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "fala/media/audio.h"
#include "fala/phonetics/phone.h"
#include "fala/stimuli/level_policy.h"
#include "fala/stimuli/logatome.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/snr_mixer.h"

namespace fala::stimuli {

/// One item's clean carrier phrase.
struct CleanSpeech {
  size_t itemIndex = 0;
  int sampleRate = 0;
  std::vector<double> mono;                ///< ±1 full scale
  phonetics::Transcription transcription;  ///< phones + words
  PhraseSegments segments;                 ///< in samples of `mono`
  std::filesystem::path wav;               ///< where the clean speech is on disk
  std::filesystem::path textgrid;
};

/// The clean speech of every item, in protocol order. TTS: synthesised and
/// written to `speechDir/<item>.wav|.TextGrid`. Recordings: checkRecordings()
/// first (every missing file listed), then each WAV and TextGrid read, and
/// when all are usable, copied byte for byte to `speechDir/<item>.<ext>`
/// (`wav` and `textgrid` then name the copies, inside the set).
std::vector<CleanSpeech> prepareSpeech(const Protocol& protocol, const std::filesystem::path& speechDir);

/// One item's clean speech read back from a built set (its speech/<item>.wav
/// and .TextGrid): the same samples and segments prepareSpeech() gave the build.
CleanSpeech loadCleanSpeech(const Protocol& protocol, size_t itemIndex, const std::filesystem::path& wav,
                            const std::filesystem::path& textgrid);

/// What mixAtSnr() needs for one item × SNR of the protocol.
MixInput mixInputFor(const Protocol& protocol, const CleanSpeech& speech, size_t snrIndex);

struct AudioStimulus {
  size_t itemIndex = 0;
  size_t snrIndex = 0;
  media::AudioBuffer master;  ///< mono, in the protocol's master encoding
  MixRecord record;
};

/// The set: pass one (every mix at unit gain) runs in the constructor to fix
/// the global gain; render() is pass two for one item × SNR. render() is
/// const and may run on several threads at once.
class AudioSet {
 public:
  AudioSet(const Protocol& protocol, std::vector<CleanSpeech> speech);

  double globalGain() const { return gain_.globalGain; }
  double setPeakAtUnitGain() const { return gain_.setPeakAtUnitGain; }
  const std::vector<CleanSpeech>& speech() const { return speech_; }
  size_t itemCount() const { return speech_.size(); }
  size_t snrCount() const { return protocol_.noise.snrs_db.size(); }

  AudioStimulus render(size_t itemIndex, size_t snrIndex) const;

 private:
  const Protocol& protocol_;
  std::vector<CleanSpeech> speech_;
  SetGain gain_;
};

}  // namespace fala::stimuli
