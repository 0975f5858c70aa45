#include "fala/experiment/frame_pacing.h"

#include <algorithm>
#include <vector>

namespace fala::experiment {

RecentMedian::RecentMedian(size_t n, double initial)
    : n_(n), initial_(initial), values_(std::min<size_t>(n, 5), initial) {}

void RecentMedian::add(double v) {
  values_.push_back(v);
  if (values_.size() > n_) values_.pop_front();
}

double RecentMedian::get() const {
  if (values_.empty()) return initial_;
  std::vector<double> v(values_.begin(), values_.end());
  std::nth_element(v.begin(), v.begin() + static_cast<ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

PacingStep nextPacedFrame(int64_t next, int64_t frameCount, double now_s, double lead_s,
                          media::FrameRate fps) {
  PacingStep step;
  if (next >= frameCount) return step;  // AudioTail
  int64_t k = next;
  // Frames that can no longer be on screen before their successor is due are dropped.
  while (k + 1 < frameCount && now_s + lead_s >= fps.frameTime_s(k + 1)) ++k;
  step.action = PacingStep::Action::Present;
  step.frame = k;
  step.dropped = k - next;
  step.decodeBudget_s = std::max(0.0, fps.frameTime_s(k) - lead_s - now_s);
  return step;
}

}  // namespace fala::experiment
