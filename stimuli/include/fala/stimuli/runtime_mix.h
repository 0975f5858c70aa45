// Noise mixed at run time for adaptive procedures (docs/adaptive.md): the
// clean speech of a built set, mixed at any SNR of the protocol's adaptive
// grid by the builder's own code (audio_set.h mixInputFor, snr_mixer.h
// mixAtSnr and toMaster) with the set's global gain. A mix at grid SNR k is,
// sample for sample, the master a constant-stimuli build with
// snrs_db = the grid would write for that item and SNR.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string_view>
#include <vector>

#include "fala/media/audio.h"
#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/snr_mixer.h"

namespace fala::stimuli {

/// Where a built set keeps item `itemIndex`'s clean speech and its
/// transcription (speech/<item>.wav|.TextGrid, or the recording's extensions).
std::filesystem::path cleanSpeechWav(const Protocol& protocol, const std::filesystem::path& setDir,
                                     size_t itemIndex);
std::filesystem::path cleanSpeechTextGrid(const Protocol& protocol, const std::filesystem::path& setDir,
                                          size_t itemIndex);

class RuntimeMixer {
 public:
  /// Reads every item's clean speech from the set folder. `globalGain` is the
  /// set's G (manifest.json "global_gain", fixed by the build over the grid).
  RuntimeMixer(const Protocol& protocol, const std::filesystem::path& setDir, double globalGain);

  /// The index of `snr_db` on the protocol's grid (noise.snrs_db); InputError
  /// naming "snr_db" when it is not a grid SNR.
  size_t gridIndex(double snr_db) const;
  /// The item's index in the protocol; InputError when unknown.
  size_t itemIndex(std::string_view itemId) const;

  /// The mix of item `itemIndex` at grid SNR `snr_db`, quantised to the
  /// protocol's master encoding exactly as the build writes masters; the
  /// manifest's record of it in `record` when given.
  media::AudioBuffer mix(size_t itemIndex, double snr_db, MixRecord* record = nullptr) const;

  double globalGain() const { return globalGain_; }
  const CleanSpeech& speech(size_t itemIndex) const { return speech_.at(itemIndex); }

 private:
  const Protocol& protocol_;
  std::vector<CleanSpeech> speech_;
  double globalGain_ = 1;
};

}  // namespace fala::stimuli
