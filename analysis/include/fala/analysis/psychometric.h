// Psychometric functions per condition (maximum likelihood on the pooled counts):
//   ψ(x) = γ + (1 − γ − λ) · F(x),   F(x) = 1 / (1 + exp(−s (x − t)))
// x: SNR in dB; t: threshold (dB, where F = 1/2); s: slope of F (1/dB).
// γ (guess rate) is fixed at chance, 1/28 with "none of the above", for the
// audio-only reference, and free in [0, 0.8] for visual conditions (speechreading
// gives above-chance answers at any SNR); λ (lapse rate) is in [0, 0.1].
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fala/analysis/design.h"

namespace fala::analysis {

struct PsychometricPoint {
  double snr_db = 0.0;
  int correct = 0, n = 0;
};

struct PsychometricParams {
  double threshold_db = 0.0, slope_per_db = 0.0, guess = 0.0, lapse = 0.0;
};

/// ψ(x) for the parameters.
double psychometric(const PsychometricParams& p, double snr_db);

/// −Σ [k log ψ(x) + (n − k) log(1 − ψ(x))] (the binomial coefficients left out).
double psychometricNll(const PsychometricParams& p, const std::vector<PsychometricPoint>& data);

struct PsychometricFit {
  std::string condition;
  bool guess_fixed = true;
  PsychometricParams params;
  double nll = 0.0;
  std::vector<PsychometricPoint> data;
  double threshold_lo = 0, threshold_hi = 0, slope_lo = 0,
         slope_hi = 0;  ///< parametric bootstrap percentiles
  int bootstrap_resamples = 0;
  std::optional<double> benefit_db;  ///< t_reference − t_condition (positive: helps); none for the reference
  double benefit_lo = 0, benefit_hi = 0;
};

/// Bounds and chance used by the fits.
struct PsychometricOptions {
  double chance = 1.0 / 28.0;
  double max_guess = 0.8, max_lapse = 0.1;
  int bootstrap_resamples = 1000;
  uint64_t seed = 1;
  /// Conditions whose γ is fixed at `chance` (the audio-only ones); none given: the design's first
  /// condition (the reference).
  std::optional<std::vector<std::string>> fixed_guess;
  bool benefits =
      true;  ///< the visual benefit against the design's first condition (false: it is not the reference)
};

/// Maximum-likelihood fit (NLopt BOBYQA from a grid of starts, best kept).
PsychometricFit fitPsychometric(const std::vector<PsychometricPoint>& data, bool guessFixed,
                                const PsychometricOptions& options);

/// Fits every condition of the design (the reference with γ fixed), bootstrap CIs and benefits.
std::vector<PsychometricFit> fitPsychometrics(const Design& design, const PsychometricOptions& options);

}  // namespace fala::analysis
