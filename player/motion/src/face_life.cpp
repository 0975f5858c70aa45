// The face-life schedule of face_life.h. Blinks: one per period of 60/rate s,
// each at a uniformly jittered place within its period (±35 % of a period),
// so the count over a minute is the rate ± 1 while intervals vary from about
// 0.3 to 1.7 periods. Gaze: shifts at jittered intervals to a new small
// direction, each a 40-ms saccade. Head: a sum of three slow sinusoids
// (0.07–0.4 Hz) per rotation and translation component, seeded phases.
#include "fala/motion/face_life.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fala::motion {
namespace {

// splitmix64: a portable stream of uniform doubles in [0, 1).
struct Stream {
  uint64_t state;
  double next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) / 9007199254740992.0;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * next(); }
};

constexpr double kSaccade_s = 0.040;
constexpr double kPi = std::numbers::pi;
constexpr std::array<double, 3> kHeadFrequencies_hz = {0.07, 0.17, 0.4};
constexpr std::array<double, 3> kHeadWeights = {0.6, 0.3, 0.1};

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

FaceLifeSchedule FaceLifeSchedule::build(const FaceLifeOptions& o, double duration_s) {
  FaceLifeSchedule s;
  s.options_ = o;
  // Independent streams per feature: switching one feature off leaves the others as they were.
  Stream blinkRng{o.seed ^ 0x626C696E6Bull}, gazeRng{o.seed ^ 0x67617A65ull}, headRng{o.seed ^ 0x68656164ull};
  if (o.blinks && o.blinkRate_per_min > 0) {
    const double period = 60.0 / o.blinkRate_per_min;
    for (int k = 0;; ++k) {
      const double start = (k + 0.5 + blinkRng.uniform(-0.35, 0.35)) * period;
      if (start > duration_s) break;
      s.blinks_.push_back({start, o.blinkDuration_s});
    }
  }
  if (o.gaze && o.gazeInterval_s > 0) {
    const double amp = o.gazeAmplitude_deg * kPi / 180.0;
    double t = gazeRng.uniform(0.3, 1.0) * o.gazeInterval_s;
    while (t < duration_s) {
      s.gaze_.push_back({t, gazeRng.uniform(-amp, amp), gazeRng.uniform(-0.6 * amp, 0.6 * amp)});
      t += gazeRng.uniform(0.5, 1.5) * o.gazeInterval_s;
    }
  }
  if (o.headMotion)
    for (double& p : s.headPhase_) p = headRng.uniform(0.0, 2.0 * kPi);
  return s;
}

FaceLifeFrame FaceLifeSchedule::at(double t_s) const {
  FaceLifeFrame f;
  for (const Blink& b : blinks_) {  // few per clip
    const double u = (t_s - b.start_s) / b.duration_s;
    if (u <= 0 || u >= 1) continue;
    f.eyelidClosure =
        std::max(f.eyelidClosure, u < 0.4 ? smoothstep(u / 0.4) : 1.0 - smoothstep((u - 0.4) / 0.6));
  }
  double yaw0 = 0, pitch0 = 0;
  for (const GazeShift& g : gaze_) {
    if (g.start_s > t_s) break;
    const double a = smoothstep((t_s - g.start_s) / kSaccade_s);
    f.gazeYaw_rad = yaw0 + a * (g.yaw_rad - yaw0);
    f.gazePitch_rad = pitch0 + a * (g.pitch_rad - pitch0);
    yaw0 = g.yaw_rad, pitch0 = g.pitch_rad;
  }
  if (options_.headMotion) {
    const double rot = options_.headRotation_deg * kPi / 180.0, tr = options_.headTranslation_mm;
    for (int c = 0; c < 6; ++c) {
      double v = 0;
      for (int h = 0; h < 3; ++h)
        v += kHeadWeights[h] * std::sin(2.0 * kPi * kHeadFrequencies_hz[h] * t_s + headPhase_[3 * c + h]);
      if (c < 3)
        f.headRotation_rad[c] = rot * v;
      else
        f.headTranslation_mm[c - 3] = tr * v;
    }
  }
  return f;
}

std::string describe(const FaceLifeOptions& o) {
  std::string s;
  if (o.blinks) s += "blinks ";
  if (o.gaze) s += "gaze ";
  if (o.headMotion) s += "head ";
  if (s.empty()) return "off";
  s.pop_back();
  return s;
}

}  // namespace fala::motion
