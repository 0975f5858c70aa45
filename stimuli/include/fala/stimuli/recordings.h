// The "recordings" speech source: per-item files found by the protocol's
// naming patterns in [speech.recordings].
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "fala/stimuli/protocol.h"

namespace fala::stimuli {

/// The files one item needs.
struct RecordingFiles {
  std::filesystem::path audio;
  std::filesystem::path textgrid;
  std::optional<std::filesystem::path> video;  ///< only when a condition is of kind "video"
};

/// Where the protocol expects an item's recordings.
RecordingFiles recordingFiles(const Protocol& protocol, const Item& item);

/// For source = "recordings": throws one InputError (at the protocol's
/// [speech.recordings] line) listing every missing file at once, with the
/// folder and naming patterns — i.e. exactly what to record and where to put
/// it. Does nothing for source = "tts".
void checkRecordings(const Protocol& protocol);

}  // namespace fala::stimuli
