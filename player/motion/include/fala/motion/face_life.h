// Eyes that live (docs/face-life.md): a seeded, deterministic schedule of
// blinks, small gaze shifts and head micro-motion, sampled per frame as an
// eyelid closure, gaze angles and a small head rotation and translation.
//
// Blink rates: Bentivoglio et al. (1997), "Analysis of blink rate patterns in
// normal subjects", Movement Disorders 12(6): mean 17 blinks/min at rest and
// 26/min in conversation (4.5/min while reading). Lid closure about 100–150 ms.
//
// Frames and units: gaze yaw about +y (positive toward the speaker's left,
// +x), pitch about +x (positive looking up); head rotation (pitch about x, yaw
// about y, roll about z) in radians about a pivot in the neck; translation in
// mm of the head frame (DESIGN.md). All zero when a feature is off.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace fala::motion {

inline constexpr double kBlinkRateRest_per_min = 17.0;          // Bentivoglio et al. 1997
inline constexpr double kBlinkRateConversation_per_min = 26.0;  // Bentivoglio et al. 1997

struct FaceLifeOptions {
  bool blinks = false;
  bool gaze = false;
  bool headMotion = false;
  uint64_t seed = 1;
  double blinkRate_per_min = kBlinkRateConversation_per_min;
  double blinkDuration_s = 0.15;   ///< lid away from open: closing 40 %, opening 60 %
  double gazeInterval_s = 1.8;     ///< mean time between gaze shifts
  double gazeAmplitude_deg = 2.5;  ///< largest yaw; pitch takes 60 % of it
  double headRotation_deg = 1.0;   ///< amplitude of each rotation component
  double headTranslation_mm = 1.0;
  bool any() const { return blinks || gaze || headMotion; }
};

struct FaceLifeFrame {
  double eyelidClosure = 0;  ///< 0 open … 1 closed (both eyes)
  double gazeYaw_rad = 0, gazePitch_rad = 0;
  glm::dvec3 headRotation_rad{0.0};  ///< (pitch, yaw, roll)
  glm::dvec3 headTranslation_mm{0.0};
};

struct Blink {
  double start_s = 0;
  double duration_s = 0;
};

struct GazeShift {
  double start_s = 0;
  double yaw_rad = 0, pitch_rad = 0;  ///< the gaze held from start_s on
};

class FaceLifeSchedule {
 public:
  FaceLifeSchedule() = default;  ///< everything off
  /// The schedule over [0, duration_s]. Identical options give identical
  /// schedules on every machine (own generator, no std distributions).
  static FaceLifeSchedule build(const FaceLifeOptions& options, double duration_s);

  FaceLifeFrame at(double t_s) const;
  const std::vector<Blink>& blinks() const { return blinks_; }
  const std::vector<GazeShift>& gazeShifts() const { return gaze_; }
  const FaceLifeOptions& options() const { return options_; }

 private:
  FaceLifeOptions options_;
  std::vector<Blink> blinks_;
  std::vector<GazeShift> gaze_;
  std::array<double, 18> headPhase_{};  ///< 3 sinusoids × 6 components
};

/// "blinks gaze head" style summary for logs ("off" when none).
std::string describe(const FaceLifeOptions& options);

}  // namespace fala::motion
