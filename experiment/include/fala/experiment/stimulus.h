// A stimulus as a session sees it: one file of a built stimulus set.
#pragma once

#include <string>

namespace fala::experiment {

struct Stimulus {
  std::string file;       ///< path relative to the stimulus folder
  std::string item;       ///< logatome id (protocol item id)
  std::string condition;  ///< condition id
  double snr_db = 0;      ///< target SNR over the logatome
  std::string sha256;     ///< expected checksum (from the manifest)
  /// An adaptive set's clean clip: the player mixes the noise at snr_db at
  /// run time (stimuli/runtime_mix.h) in place of the clip's own audio.
  bool runtimeMix = false;
};

}  // namespace fala::experiment
