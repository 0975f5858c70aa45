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
};

}  // namespace fala::experiment
