// Work units of a stimulus-set build and their split into shards
// (`--shard K/N`, for job arrays; docs/stimuli.md §8).
//
// In protocol order, per item: one *audio unit* (its masters and its
// audio-only clips at every SNR), then one *picture unit* per talking-head or
// video condition (that condition's clip at every SNR, the pictures made once).
// Unit u (0-based, in that order) belongs to shard (u mod N) + 1, so N tasks
// build disjoint files into the same folder; each writes its own shard
// manifest and the one that finds all N merges them.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fala/stimuli/protocol.h"

namespace fala::stimuli {

struct Shard {
  int k = 1;  ///< 1 … n
  int n = 1;
  std::string label() const { return std::to_string(k) + "/" + std::to_string(n); }
};

/// "K/N" with 1 ≤ K ≤ N → Shard; InputError (key "--shard") otherwise.
Shard parseShard(const std::string& text);

struct WorkUnit {
  size_t item = 0;
  std::optional<size_t> condition;  ///< a talking-head or video condition; none = the audio unit
};

/// Every unit of the protocol, in order.
std::vector<WorkUnit> allUnits(const Protocol& protocol);
/// The units of one shard, in order.
std::vector<WorkUnit> shardUnits(const Protocol& protocol, const Shard& shard);

/// `dir`/manifest.shard-K-of-N.json
std::filesystem::path shardManifestPath(const std::filesystem::path& dir, const Shard& shard);

struct MergeResult {
  bool merged = false;
  std::vector<Shard> missing;  ///< shards whose manifest is not there yet
};

/// Merges the shard manifests of an N-shard build into manifest.csv/json once
/// all N are present; writes nothing while some are missing. InputError when
/// shards come from different protocols.
MergeResult mergeShardManifests(const std::filesystem::path& dir, int n);

/// N of the shard manifests found in `dir` (InputError when there are none).
int shardCountIn(const std::filesystem::path& dir);

}  // namespace fala::stimuli
