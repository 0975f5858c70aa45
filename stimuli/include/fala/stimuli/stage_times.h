// Where the time of a stimulus-set build goes: wall seconds spent in each
// stage, summed over the threads that ran it, and how many frames and clips
// they made (docs/stimuli.md §10).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>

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

/// What the stages produced, to turn their seconds into a cost per frame.
enum class Tally {
  FramesRendered,  ///< talking-head frames rendered (plus stills and decoded recording frames)
  FramesEncoded,   ///< frames given to the FFV1 encoder
  FramesReused,    ///< frames whose packet repeats the previous frame's (held posture, still)
  Clips,           ///< clips muxed
  ClipBytes,       ///< their size
};
inline constexpr size_t kTallyCount = 5;

/// Display name of a stage ("speech", "mixing", …).
const char* stageName(Stage stage);
/// Display name of a tally ("frames_rendered", …).
const char* tallyName(Tally tally);

/// Seconds per stage. One object per thread; add() the threads' together at the end.
class StageTimes {
 public:
  void add(Stage stage, double seconds) { s_[static_cast<size_t>(stage)] += seconds; }
  void add(const StageTimes& other);
  double operator[](Stage stage) const { return s_[static_cast<size_t>(stage)]; }
  double total_s() const;

  void count(Tally tally, int64_t n = 1) { n_[static_cast<size_t>(tally)] += n; }
  int64_t operator[](Tally tally) const { return n_[static_cast<size_t>(tally)]; }

 private:
  std::array<double, kStageCount> s_{};
  std::array<int64_t, kTallyCount> n_{};
};

/// times->count(tally, n) when `times` is not null.
inline void tally(StageTimes* times, Tally t, int64_t n = 1) {
  if (times) times->count(t, n);
}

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
