// Where a take's speech starts and ends, and where its clap is.
//
// The detector works on short-time energy (docs/recordings.md "Finding the
// start"): the level L[t] = 10 log10(mean x² + 1e-12) of 10-ms frames every
// 2.5 ms. The noise floor F is the 10th percentile of L over the take; a frame
// is active when L ≥ max(F + 15 dB, P − 45 dB), P the take's loudest frame.
// Active frames closer than 200 ms are joined into events. An event is a
// **clap** when it is short (≤ 150 ms), sharp (from the threshold to its
// peak within 10 ms) and broadband (over its loudest 10 ms, at least a third
// of the energy above 2.5 kHz, where a vowel has little); every other event
// longer than 100 ms is speech. The **carrier onset** is the first speech
// frame after the last clap (or from the start without one); the speech ends
// with the last speech event. The onset must follow at least 100 ms of quiet
// (a take that starts mid-word has no onset to find).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace fala::recordings {

struct OnsetOptions {
  double frame_s = 0.010;
  double hop_s = 0.0025;
  double aboveFloor_db = 15;
  double belowPeak_db = 45;
  double join_s = 0.200;
  double clapMaxDuration_s = 0.150;
  double clapMaxRise_s = 0.010;
  double clapHighShare = 1.0 / 3.0;
  double clapHighFrom_hz = 2500;
  double speechMinDuration_s = 0.100;
  double quietBefore_s = 0.100;
};

/// One event: times in seconds from the take's first sample.
struct Event {
  double start_s = 0;
  double end_s = 0;
  double peak_s = 0;     ///< the loudest sample inside it
  double rise_s = 0;     ///< from its first active frame to its loudest frame
  double highShare = 0;  ///< energy above clapHighFrom_hz over its loudest frame / all
  bool clap = false;
};

struct TakeTiming {
  double floor_db = 0;      ///< noise floor (dBFS of the frames)
  double threshold_db = 0;  ///< activity threshold
  std::vector<Event> events;
  std::optional<Event> clap;  ///< the last clap before the speech
  double speechStart_s = 0;   ///< the carrier onset
  double speechEnd_s = 0;
};

/// Finds the events, the clap and the speech of a mono take. Throws
/// InputError naming `name` when there is no speech, or when the speech
/// starts without quiet before it (no carrier onset or lead-in).
TakeTiming findTakeTiming(std::span<const double> mono, int sampleRate, const std::string& name,
                          const OnsetOptions& options = {});

}  // namespace fala::recordings
