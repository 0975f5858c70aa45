// The audio clock's estimator (AudioPlayer, without a device clock): the
// largest of the values reported over a sliding window, on times the caller
// gives (the wall clock in AudioPlayer, a fake clock in tests).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace fala::media {

/// The largest value added over the last ~3 s (12 buckets of 250 ms). Used
/// for (time heard − wall clock): every report is at most the truth, so the
/// largest recent one is the best estimate. The window lets the estimate come
/// down when the device loses time (a real device's underrun) or runs slower
/// than the wall clock (crystal drift: 100 ppm is 0.3 ms over the window).
class RecentMax {
 public:
  /// A value reported at time at_s (seconds, ≥ 0, non-decreasing between calls).
  void add(double value, double at_s) {
    const int64_t id = bucketOf(at_s);
    Bucket& b = buckets_[static_cast<size_t>(id % kBuckets)];
    if (b.id != id) b = {id, value};
    b.max = std::max(b.max, value);
  }
  /// The largest value added in the bucket of `at_s` and the 11 before it
  /// (2.75–3 s back); false when nothing was added there.
  bool get(double at_s, double& out) const {
    const int64_t now = bucketOf(at_s);
    bool any = false;
    for (const Bucket& b : buckets_) {
      if (b.id <= now - kBuckets || b.id > now) continue;
      out = any ? std::max(out, b.max) : b.max;
      any = true;
    }
    return any;
  }
  void clear() { buckets_.fill(Bucket{}); }

 private:
  static constexpr int64_t kBuckets = 12;
  static constexpr double kBucket_s = 0.25;
  static int64_t bucketOf(double t_s) { return static_cast<int64_t>(std::floor(t_s / kBucket_s)); }
  struct Bucket {
    int64_t id = std::numeric_limits<int64_t>::min() / 2;
    double max = 0;
  };
  std::array<Bucket, kBuckets> buckets_{};
};

}  // namespace fala::media
