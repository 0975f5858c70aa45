// manifest.json / manifest.csv of a stimulus set: per file the ids, condition,
// SNRs, levels, seed, logatome boundaries, durations, SHA-256, fala version
// and protocol hash (docs/stimuli.md §8).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/snr_mixer.h"

namespace fala::stimuli {

/// One file of the set with what the manifest says about it.
struct ManifestFile {
  std::string file;                         ///< relative to the set's folder
  size_t item = 0, snr = 0, condition = 0;  ///< protocol indices
  MixRecord record;
  std::string cleanSpeech;  ///< the item's clean speech WAV, relative to the set's folder
  std::string master;       ///< the item × SNR master, relative
  std::string sha256;
  int64_t videoFrames = 0;
};

/// The manifest as JSON text: the set's header (fala version and commit,
/// protocol and its hash, study, global gain, set peak, peak limit) and
/// `files`; with a non-empty `shard` ("K/N") it is that shard's manifest.
std::string manifestJson(const Protocol& protocol, const AudioSet& set, std::span<const ManifestFile> files,
                         const std::string& shard = "");

/// The CSV form of a manifest's JSON text (one row per file, fixed columns).
std::string manifestCsv(const std::string& json);

/// The manifest's own hash: SHA-256 (lowercase hex) of its JSON without the
/// key `manifest_sha256`, serialised compactly with keys in sorted order (so
/// the same content always gives the same hash). InputError when `text` is
/// not a JSON object.
std::string manifestContentHash(std::string_view text, const std::string& name = "manifest.json");

/// `text` with `manifest_sha256` set to its content hash, as written (indent 2).
std::string sealManifest(std::string_view text);

/// Writes `dir`/manifest.json (sealed: with its manifest_sha256) and
/// manifest.csv (atomically) from a manifest's JSON text, its files sorted
/// into protocol order (item, SNR, condition).
void writeManifest(const std::filesystem::path& dir, const std::string& json);

}  // namespace fala::stimuli
