// Where the time of a stimulus-set build goes: wall seconds spent in each
// stage, summed over the threads that ran it (docs/stimuli.md §10).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>

namespace fala::stimuli {

enum class Stage {
  Speech,     ///< clean speech: TTS synthesis (or reading recordings), WAV + TextGrid
  Mixing,     ///< noise and mixes: the global-gain pass and every item × SNR mix
  Masters,    ///< writing the master WAVs
  Heads,      ///< per worker: loading and rigging the head, creating its GL context
  Rendering,  ///< talking-head frames, the still, decoding recordings
  Encoding,   ///< FFV1 encoding
  Muxing,     ///< writing clips from encoded video + PCM (container, file, rename)
  Hashing,    ///< SHA-256 of outputs and inputs, journal entries, resume checks
  Manifest,   ///< manifest.json / manifest.csv, shard merge
};
inline constexpr size_t kStageCount = 9;

/// Display name of a stage ("speech", "mixing", …).
const char* stageName(Stage stage);

/// Seconds per stage. One object per thread; add() the threads' together at the end.
class StageTimes {
 public:
  void add(Stage stage, double seconds) { s_[static_cast<size_t>(stage)] += seconds; }
  void add(const StageTimes& other);
  double operator[](Stage stage) const { return s_[static_cast<size_t>(stage)]; }
  double total_s() const;

 private:
  std::array<double, kStageCount> s_{};
};

/// Adds the wall time from construction to destruction to one stage
/// (nothing when `times` is null).
class StageTimer {
 public:
  StageTimer(StageTimes* times, Stage stage)
      : times_(times), stage_(stage), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    if (times_)
      times_->add(stage_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  StageTimes* times_;
  Stage stage_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace fala::stimuli
