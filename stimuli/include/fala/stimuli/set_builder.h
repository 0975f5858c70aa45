// `fala stimuli build`: the whole stimulus set of a protocol — clean speech,
// the global gain, masters, clips of every condition, manifest — resumable
// (build_journal.h), parallel over work units and splittable into shards
// (shards.h). docs/stimuli.md §8.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>

#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/shards.h"
#include "fala/stimuli/stage_times.h"

namespace fala::stimuli {

struct SetBuildOptions {
  std::filesystem::path protocol;
  std::filesystem::path outDir;
  int jobs = 2;  ///< worker threads, each building whole units
  Shard shard;
};

/// Optional callbacks, called on the building thread (onUnitDone under a lock).
struct SetBuildObserver {
  std::function<void(const Protocol&, const Shard&)> onProtocol;  ///< loaded and valid
  std::function<void(const AudioSet&)> onAudioSet;                ///< clean speech ready, global gain fixed
  std::function<void(size_t done, size_t total)> onUnitDone;      ///< after each unit
};

struct SetBuildReport {
  size_t files = 0;  ///< files in this build's manifest (its shard's, when sharded)
  size_t units = 0;  ///< work units of this shard
  bool sharded = false;
  bool merged = false;  ///< sharded: this shard found all N and merged the manifests
  int jobs = 1;
  double wall_s = 0;
  double cpu_s = 0;   ///< process CPU time (every thread: workers, llvmpipe, FFV1 slices)
  StageTimes stages;  ///< wall seconds per stage, summed over threads
};

/// Builds the set of `options.protocol` into `options.outDir` (docs/stimuli.md
/// §8). Recordings are checked before any output is made. Errors of any
/// worker stop the build and are rethrown (the first one).
SetBuildReport buildSet(const SetBuildOptions& options, const SetBuildObserver& observer = {});

}  // namespace fala::stimuli
