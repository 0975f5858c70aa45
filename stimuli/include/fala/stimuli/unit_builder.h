// Building one work unit of a stimulus set (shards.h): an item's masters and
// audio-only clips, or an item × picture condition's clips at every SNR, with
// the pictures made and encoded once (docs/stimuli.md §8).
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fala/compose/talking_head.h"
#include "fala/media/clip.h"
#include "fala/render/image.h"
#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/manifest.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/stage_times.h"

namespace fala::stimuli {

/// What every unit of a build shares (read-only while the workers run).
struct BuildContext {
  const Protocol& protocol;
  const AudioSet& set;
  std::filesystem::path dir;
  media::VideoFormat stillFormat;     ///< set_pictures.h stillFormat()
  std::vector<render::Image> stills;  ///< per condition: its still (audio-only conditions only)
  std::vector<std::string> inputs;    ///< per item: build_journal.h itemInputs()

  /// The item's clean speech WAV, relative to `dir`.
  std::string cleanSpeech(size_t item) const;
  /// "masters/<item>_<snr>.wav"
  std::string masterName(size_t item, size_t snr) const;
};

/// Per worker thread: one TalkingHead (its own EGL context) per head × size.
class HeadCache {
 public:
  compose::TalkingHead& get(const Condition& condition, StageTimes* times = nullptr);

 private:
  std::map<std::string, std::unique_ptr<compose::TalkingHead>> heads_;
};

/// The item's masters (masters/<item>_<snr>.wav) and its clip of every
/// audio-only condition at every SNR. Files already done (build_journal.h) are kept.
std::vector<ManifestFile> buildAudioUnit(const BuildContext& context, size_t item,
                                         StageTimes* times = nullptr);

/// The clips of one talking-head or video condition of an item at every SNR:
/// the pictures are rendered (or the recording decoded) and encoded once,
/// only when some clip has to be written, and muxed with each SNR's master.
std::vector<ManifestFile> buildPictureUnit(const BuildContext& context, size_t item, size_t condition,
                                           HeadCache& heads, StageTimes* times = nullptr);

}  // namespace fala::stimuli
