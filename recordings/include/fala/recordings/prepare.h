// `fala recordings prepare <raw-dir> -o <rec-dir> --protocol <p>`: one raw
// take per item → the recordings folder the stimulus builder reads
// (docs/recordings.md). Per item: the take's start (carrier onset, after a
// clap if there is one), audio and video cut at the same instant, the video
// brought to the protocol's size and rate, and phone and word TextGrids from
// aligning the take to its known text. Every step is reported.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fala/recordings/align_dtw.h"
#include "fala/recordings/onset.h"
#include "fala/recordings/video_convert.h"
#include "fala/stimuli/protocol.h"

namespace fala::recordings {

struct PrepareOptions {
  double preroll_s = 0.25;   ///< kept before the carrier onset (never reaching back to the clap)
  double postroll_s = 0.25;  ///< kept after the speech ends
  OnsetOptions onset;
  AlignOptions align;
};

/// The raw files of one take.
struct RawTake {
  std::string itemId;
  std::optional<std::filesystem::path> audio;  ///< a sound file (WAV, FLAC …): the speech, when present
  std::optional<std::filesystem::path> video;  ///< a video file FFmpeg reads
};

/// What was done to one take (all times in seconds of the raw speech audio).
struct TakeReport {
  RawTake raw;
  TakeTiming timing;
  double cutFrom_s = 0, cutTo_s = 0;
  /// Separate sound file and video: video time = sound time − offset_s (from the two claps).
  std::optional<double> videoOffset_s;
  std::optional<ConversionPlan> video;
  double sourceFps = 0, targetFps = 0;
  int64_t framesWritten = 0;
  double alignmentCost = 0;
  std::vector<std::filesystem::path> written;
  /// One line: what was found and done.
  std::string describe() const;
};

/// The takes of `rawDir`, one per protocol item, by file name: `<item>.<ext>`
/// (sound extensions wav, flac, ogg, aif, aiff, w64; anything else is a video).
/// Throws one InputError listing every problem at once: a take whose name is
/// no item of the protocol (no text for it), an item without a take, two takes
/// of one kind for an item, and, when the protocol has a video condition, an
/// item without a video.
std::vector<RawTake> findRawTakes(const stimuli::Protocol& protocol, const std::filesystem::path& rawDir);

/// Prepares every take into `outDir` with the protocol's [speech.recordings]
/// file patterns. `progress` is called after each take. InputError naming the
/// file for a take without a carrier onset, a video FFmpeg cannot read, a
/// separate sound file and video without a clap in both.
std::vector<TakeReport> prepareRecordings(const stimuli::Protocol& protocol,
                                          const std::filesystem::path& rawDir,
                                          const std::filesystem::path& outDir,
                                          const PrepareOptions& options = {},
                                          const std::function<void(const TakeReport&)>& progress = {});

}  // namespace fala::recordings
