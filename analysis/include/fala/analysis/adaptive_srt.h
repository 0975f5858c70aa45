// SRTs of adaptive procedures (docs/adaptive.md): per subject and condition
// the mean SNR of the track's last N reversal points (N = the protocol's
// srt_reversals, stored with every trial), per condition their mean, and the
// benefit in dB of each condition over the reference (SRT_reference −
// SRT_condition, positive when the condition needs less SNR) with a paired
// t test and a Wilcoxon signed-rank test across subjects.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fala/analysis/significance.h"
#include "fala/analysis/trials.h"

namespace fala::analysis {

struct TrackPoint {
  int track_trial = 0;
  double snr_db = 0;
  bool correct = false;
  bool reversal = false;
};

struct TrackResult {
  std::string subject, condition;
  std::vector<TrackPoint> points;  ///< in track order
  int reversals = 0;
  int srt_reversals = 0;
  std::optional<double> srt_db;  ///< none when the track has fewer than srt_reversals reversals
  std::string rule;
  double target_percent = 50;
};

struct ConditionSrt {
  std::string condition;
  int subjects = 0;  ///< with an SRT
  double mean_db = 0, sd_db = 0;
};

struct SrtBenefit {
  std::string condition, reference;
  std::vector<std::string> subjects;  ///< with an SRT in both conditions
  std::vector<double> benefit_db;     ///< per subject: SRT_reference − SRT_condition
  double mean_db = 0;
  TestResult t, wilcoxon;
};

struct AdaptiveAnalysis {
  std::vector<TrackResult> tracks;  ///< subject order of the input, then `conditions` order
  std::vector<ConditionSrt> conditions;
  std::vector<SrtBenefit> benefits;
  std::vector<std::string> notes;  ///< tracks without an SRT, subjects left out of a test
};

/// True when any trial carries adaptive track state.
bool hasAdaptiveTrials(const std::vector<Trial>& trials);

/// The SRT of reversal SNRs: the mean of the last `n`; none when fewer.
std::optional<double> meanOfLastReversals(const std::vector<double>& reversals_db, int n);

/// The analysis of the adaptive trials. `conditions` in report order (the
/// reference first when `reference` is non-empty and present).
AdaptiveAnalysis analyseAdaptive(const std::vector<Trial>& trials, const std::vector<std::string>& conditions,
                                 const std::string& reference);

}  // namespace fala::analysis
