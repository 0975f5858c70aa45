// Adaptive tracks (docs/adaptive.md): the SNR of each trial follows the
// answers by an up-down rule — 1-up-n-down (Levitt 1971, JASA 49:467) or
// the weighted up-down of Kaernbach (1991, Percept Psychophys 49:227) — on
// the protocol's SNR grid, one track per condition, randomly interleaved.
// The tracks are a pure function of the protocol, the subject's seed and the
// answers so far: a session resumed after a crash replays the stored answers
// and goes on exactly where it stopped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fala/stimuli/protocol.h"

namespace fala::experiment {

/// What one answer did to its track: stored with the trial (docs/database.md).
struct TrackStep {
  double snr_db = 0;      ///< the SNR presented
  int trackTrial = 0;     ///< 0-based index of the trial within its track
  double step_db = 0;     ///< the change of SNR this answer caused (+ up, − down, 0 none)
  int reversals = 0;      ///< the track's reversals after this answer
  int direction = 0;      ///< +1 last move up, −1 down, 0 no move yet (after this answer)
  bool reversal = false;  ///< this answer reversed the track's direction: snr_db is a reversal point
};

class AdaptiveTrack {
 public:
  explicit AdaptiveTrack(const stimuli::ProcedureSettings& procedure);

  /// The SNR of the track's next trial (a grid SNR).
  double snr_db() const;
  /// The stopping rule is met (stop_reversals reached, or max_trials).
  bool done() const;
  int trials() const { return trials_; }
  int reversals() const { return static_cast<int>(reversalSnrs_db_.size()); }
  int direction() const { return direction_; }
  const std::vector<double>& reversalSnrs_db() const { return reversalSnrs_db_; }

  /// Applies the answer to the trial at snr_db(): 1-up-n-down steps down after
  /// n correct answers in a row and up after any wrong one; weighted steps
  /// down by Δ after a correct answer and up by Δ·p/(1−p) after a wrong one.
  /// The step size is that of the reversal count after this answer; the SNR
  /// is clamped to [min_snr_db, max_snr_db].
  TrackStep answer(bool correct);

  /// The SRT: the mean SNR of the last srt_reversals reversal points; none
  /// while the track has fewer reversals.
  std::optional<double> srt_db() const;

 private:
  const stimuli::ProcedureSettings* p_;
  int64_t level_ = 0;  ///< the SNR as a grid index: min_snr_db + level·grid_db
  int64_t top_ = 0;    ///< the grid's last index
  int trials_ = 0;
  int direction_ = 0;
  int correctRun_ = 0;
  std::vector<double> reversalSnrs_db_;
};

/// The SRT of a list of reversal SNRs: the mean of the last `n`; none when fewer.
std::optional<double> srtOfReversals(const std::vector<double>& reversals_db, int n);

/// One subject's tracks: one per condition, each trial's track drawn at
/// random among the unfinished ones and its item from a seeded shuffle of the
/// items (every item once per cycle of the track, never twice in a row).
class AdaptivePlan {
 public:
  AdaptivePlan(const stimuli::ProcedureSettings& procedure, std::vector<std::string> conditions,
               std::vector<std::string> items, uint64_t seed);

  struct Next {
    size_t track = 0;
    std::string condition, item;
    double snr_db = 0;
    int trackTrial = 0;
  };
  bool done() const;
  /// The next trial; InternalError when done().
  Next next() const;
  /// Applies the answer to the next trial (next()).
  TrackStep answer(bool correct);
  int answered() const { return answered_; }
  /// Trials of the whole plan when it has a trial limit (max_trials × tracks), else answered + 1
  /// while running (the end depends on the answers).
  int totalEstimate() const;
  const std::vector<AdaptiveTrack>& tracks() const { return tracks_; }
  const std::vector<std::string>& conditions() const { return conditions_; }
  std::optional<size_t> trackOf(const std::string& condition) const;

 private:
  std::string itemFor(size_t track, int trackTrial) const;
  const stimuli::ProcedureSettings* p_;
  std::vector<std::string> conditions_, items_;
  uint64_t seed_ = 0;
  std::vector<AdaptiveTrack> tracks_;
  int answered_ = 0;
};

}  // namespace fala::experiment
