// The voting window's frame pacing rule (docs/session-gui.md, "A/V sync") as
// pure functions of the clocks, so that it is tested on a fake clock: which
// frame to present next, which are dropped, how long the decoder may be
// waited for, and when to swap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "fala/media/clip.h"

namespace fala::experiment {

/// Median of the last `n` values added (robust against a single slow frame).
/// Starts as if `initial` had been seen a few times (min(n, 5)), so that the
/// first values (a cold first swap) do not steer the first frames alone.
class RecentMedian {
 public:
  RecentMedian(size_t n, double initial);
  void add(double v);
  double get() const;

 private:
  size_t n_;
  double initial_;
  std::deque<double> values_;
};

/// What the pacer does in one step while a clip plays.
struct PacingStep {
  enum class Action {
    AudioTail,  ///< every frame handed out: the audio's tail plays, nothing to draw
    Present,    ///< fetch frame `frame` (waiting for the decoder at most `decodeBudget_s`) and present it
  };
  Action action = Action::AudioTail;
  int64_t frame = -1;         ///< k
  int64_t dropped = 0;        ///< frames from `next` skipped before k: they cannot be on screen in time
  double decodeBudget_s = 0;  ///< until frame k has to be drawn: k / fps − lead − now, ≥ 0
};

/// The step after frames [0, next) were handed out, at audio time `now_s`,
/// when fetching, drawing and swapping a frame takes `lead_s` (the medians of
/// the last frames): the first frame from `next` that can still be on screen
/// before its successor is due, k = the largest with now + lead ≥ (k) / fps
/// among those whose successor is already due, i.e. every frame j ≥ next
/// with now + lead ≥ (j + 1) / fps is dropped.
PacingStep nextPacedFrame(int64_t next, int64_t frameCount, double now_s, double lead_s,
                          media::FrameRate fps);

/// The audio time at which to call the swap so that it returns when frame k
/// is due (k / fps): one median swap duration before.
inline double swapTarget_s(int64_t k, media::FrameRate fps, double swap_s) {
  return fps.frameTime_s(k) - swap_s;
}

}  // namespace fala::experiment
