// Psychometric functions per condition (maximum likelihood on the pooled counts):
//   ψ(x) = γ + (1 − γ − λ) · F(x),   F(x) = 1 / (1 + exp(−s (x − t)))
// x: SNR in dB; t: midpoint of F (dB, F = 1/2; α); s: slope of F (1/dB; β).
// γ (guess rate) is fixed at chance, 1/28 with "none of the above", for the
// audio-only reference, and free in [0, 0.8] for visual conditions (speechreading
// gives above-chance answers at any SNR); λ (lapse rate) is in [0, 0.1].
//
// The midpoint t sits at ψ = γ + (1 − γ − λ)/2, a percent correct that differs
// between conditions whose γ differ, so it is not a threshold to compare. The
// speech reception threshold SRT_p is the SNR where ψ = p (p fixed, 0.5 by
// default): F* = (p − γ)/(1 − γ − λ), SRT_p = t + ln(F*/(1 − F*))/s, defined
// only when γ < p < 1 − λ. The visual benefit is SRT_p(reference) − SRT_p(condition).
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
  double midpoint_db = 0.0, slope_per_db = 0.0, guess = 0.0, lapse = 0.0;
};

/// ψ(x) for the parameters.
double psychometric(const PsychometricParams& p, double snr_db);

/// The SNR (dB) where ψ = percent/100; none when ψ never equals it (percent/100 ≤ γ or ≥ 1 − λ).
std::optional<double> speechReceptionThreshold(const PsychometricParams& p, double percent);

/// −Σ [k log ψ(x) + (n − k) log(1 − ψ(x))] (the binomial coefficients left out).
double psychometricNll(const PsychometricParams& p, const std::vector<PsychometricPoint>& data);

struct PsychometricFit {
  std::string condition;
  bool guess_fixed = true;
  PsychometricParams params;
  double nll = 0.0;
  std::vector<PsychometricPoint> data;
  double midpoint_lo = 0, midpoint_hi = 0, slope_lo = 0,
         slope_hi = 0;  ///< parametric bootstrap percentiles
  int bootstrap_resamples = 0;
  double srt_percent = 50.0;     ///< the percent correct of the SRT
  std::optional<double> srt_db;  ///< SNR where ψ = srt_percent; none: ψ never reaches it (srt_note says why)
  /// Parametric bootstrap percentiles of the SRT; none where a bound is not finite (refits whose ψ
  /// never reaches srt_percent count as SRT = ±∞).
  std::optional<double> srt_lo, srt_hi;
  std::string srt_note;  ///< why srt_db or a CI bound is undefined; empty when both are defined
  /// SRT(reference) − SRT(condition) in dB (positive: the condition helps); none for the reference
  /// and where either SRT is undefined.
  std::optional<double> benefit_db;
  std::optional<double> benefit_lo, benefit_hi;  ///< paired bootstrap differences, percentiles
  std::string benefit_note;                      ///< why the benefit or a bound is undefined
};

/// Bounds and chance used by the fits.
struct PsychometricOptions {
  double chance = 1.0 / 28.0;
  double max_guess = 0.8, max_lapse = 0.1;
  int bootstrap_resamples = 1000;
  double srt_percent = 50.0;  ///< SRT level in percent correct (in (0, 100))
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
