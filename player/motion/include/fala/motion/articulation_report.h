// What a trajectory does in time, measured the way a lipreader would judge
// it: how fast each point moves, whether [p b m] and [f v] hold their contact
// through the acoustic interval, how short the transitions are and how much
// the lip aperture changes between two video frames. `fala articulation`
// reports these (docs/articulation.md says what each figure means).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fala/motion/trajectory.h"
#include "fala/visemes/viseme.h"

namespace fala::motion {

struct ArticulationOptions {
  double sampleRate_hz = 1000;  ///< the trajectory is sampled at this rate for speeds and contact
  double fps = 30;              ///< video rate for the per-frame figures
  double contactTolerance_mm =
      0.5;  ///< "in contact": aperture (bilabial) or P3's distance to its target (labiodental) within this
  double restLipGap_mm = 0.0;  ///< VisemeModel::restLipGap_mm
};

/// Figures of one fiducial point.
struct PointFigures {
  double peakSpeed_mm_s = 0, peakSpeedAt_s = 0;
  double peakAcceleration_mm_s2 = 0, peakAccelerationAt_s = 0;
  std::string peakSpeedPhone;  ///< the phone whose interval holds the peak ("" in silence)
  /// Eq. 1's peak speed per transition (consecutive knots): 1.5 |Δ| / Δt.
  std::vector<double> transitionPeaks_mm_s;
  double transitionP99_mm_s = 0;  ///< 99th percentile of transitionPeaks_mm_s
};

/// A [p b m] or [f v] segment.
struct ContactFigures {
  size_t segment = 0;
  std::string phone, viseme, kind;  ///< kind: "bilabial" | "labiodental"
  double start_s = 0, end_s = 0;
  double shareInContact = 0;  ///< of the acoustic interval, aperture (or P3's miss) ≤ tolerance
  /// Contact (aperture ≤ 0, or P3 within the tolerance of its target) onset and
  /// release relative to the acoustic onset and offset, seconds; none: no contact.
  std::optional<double> onsetOffset_s, releaseOffset_s;
  bool releasedInto = true;  ///< false: the contact lasts into the rest after the utterance
  /// The lips were already together in a silence before (the closed-mouth rest
  /// of §V): the contact began there, so its onset says nothing of the timing.
  bool closedFromRest = false;
  int frames = 0;        ///< video frames whose time falls inside the interval
  int closedFrames = 0;  ///< of those, frames in contact
};

struct ArticulationFigures {
  std::array<PointFigures, visemes::kFiducialCount> points;
  std::vector<ContactFigures> contacts;
  double shortestTransition_s = 0, medianTransition_s = 0;  ///< between consecutive knots, any point
  double maxFrameApertureChange_mm = 0, maxFrameApertureChangeAt_s = 0;  ///< visible aperture, at fps
  double duration_s = 0;
};

/// Measures a trajectory over the track's time span.
ArticulationFigures measureArticulation(const FiducialTrajectory& trajectory,
                                        const visemes::VisemeTrack& track,
                                        const ArticulationOptions& options = {});

/// The lip aperture a viewer sees: restLipGap + P1y − P3y, never below 0 (the lips stop each other).
double visibleAperture_mm(const visemes::Posture& posture, double restLipGap_mm);
// The articulation plot is in the plots library: fala/plots/articulation_plot.h.

}  // namespace fala::motion
