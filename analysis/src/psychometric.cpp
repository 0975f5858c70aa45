#include "fala/analysis/psychometric.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlopt.h>

#include "fala/analysis/random.h"
#include "fala/analysis/tables.h"

namespace fala::analysis {

double psychometric(const PsychometricParams& p, double x) {
  const double f = 1.0 / (1.0 + std::exp(-p.slope_per_db * (x - p.midpoint_db)));
  return p.guess + (1.0 - p.guess - p.lapse) * f;
}

std::optional<double> speechReceptionThreshold(const PsychometricParams& p, double percent) {
  const double target = percent / 100.0;
  const double span = 1.0 - p.guess - p.lapse;
  if (!(target > p.guess) || !(target < 1.0 - p.lapse) || !(span > 0) || !(p.slope_per_db > 0))
    return std::nullopt;
  const double f = (target - p.guess) / span;  // F at the SRT, in (0, 1)
  return p.midpoint_db + std::log(f / (1.0 - f)) / p.slope_per_db;
}

double psychometricNll(const PsychometricParams& p, const std::vector<PsychometricPoint>& data) {
  double nll = 0.0;
  for (const auto& d : data) {
    const double psi = std::clamp(psychometric(p, d.snr_db), 1e-300, 1.0 - 1e-16);
    nll -= d.correct * std::log(psi) + (d.n - d.correct) * std::log1p(-psi);
  }
  return nll;
}

namespace {

// x = (t, s, λ[, γ]).
struct Problem {
  const std::vector<PsychometricPoint>* data;
  bool guessFixed;
  double chance;
};

PsychometricParams unpack(const double* x, const Problem& p) {
  return {x[0], x[1], p.guessFixed ? p.chance : x[3], x[2]};
}

double objective(unsigned, const double* x, double*, void* ctx) {
  const auto* p = static_cast<const Problem*>(ctx);
  return psychometricNll(unpack(x, *p), *p->data);
}

struct Bounds {
  std::vector<double> lo, hi;
};

Bounds bounds(const std::vector<PsychometricPoint>& data, bool guessFixed, const PsychometricOptions& o) {
  double xmin = data.front().snr_db, xmax = xmin;
  for (const auto& d : data) xmin = std::min(xmin, d.snr_db), xmax = std::max(xmax, d.snr_db);
  const double span = std::max(xmax - xmin, 1.0);
  Bounds b{{xmin - 2 * span, 1e-3, 0.0}, {xmax + 2 * span, 5.0, o.max_lapse}};
  if (!guessFixed) b.lo.push_back(0.0), b.hi.push_back(o.max_guess);
  return b;
}

// tight: the reported fit; else a bootstrap refit, whose percentiles need far less precision.
double minimise(Problem& prob, const Bounds& b, std::vector<double>& x, bool tight = true) {
  const unsigned n = static_cast<unsigned>(x.size());
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, n);
  nlopt_set_lower_bounds(opt, b.lo.data());
  nlopt_set_upper_bounds(opt, b.hi.data());
  nlopt_set_min_objective(opt, objective, &prob);
  nlopt_set_xtol_rel(opt, tight ? 1e-12 : 1e-6);
  nlopt_set_ftol_abs(opt, tight ? 1e-13 : 1e-7);
  nlopt_set_maxeval(opt, tight ? 20000 : 800);
  for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], b.lo[i], b.hi[i]);
  // Initial trust region: a refit starts at the MLE and moves little (t in dB, s in 1/dB, λ, γ).
  std::vector<double> step =
      tight ? std::vector<double>{3.0, 0.05, 0.02, 0.05} : std::vector<double>{1.0, 0.02, 0.01, 0.02};
  step.resize(n);
  nlopt_set_initial_step(opt, step.data());
  double f = std::numeric_limits<double>::infinity();
  if (nlopt_optimize(opt, x.data(), &f) < 0) f = objective(n, x.data(), nullptr, &prob);
  nlopt_destroy(opt);
  return f;
}

// Best of a grid of starts, then a restart from the best (BOBYQA stalls on flat ridges).
std::vector<double> multiStart(Problem& prob, const Bounds& b, double& best) {
  const auto& data = *prob.data;
  best = std::numeric_limits<double>::infinity();
  std::vector<double> bestX;
  for (double tFrac : {0.25, 0.5, 0.75})
    for (double s : {0.1, 0.3, 1.0})
      for (double g : {0.05, 0.3}) {
        const double t = data.front().snr_db + tFrac * (data.back().snr_db - data.front().snr_db);
        std::vector<double> x = {t, s, 0.02};
        if (!prob.guessFixed)
          x.push_back(g);
        else if (g != 0.05)
          continue;
        const double f = minimise(prob, b, x);
        if (f < best) best = f, bestX = x;
      }
  std::vector<double> x = bestX;
  const double f = minimise(prob, b, x);
  if (f < best) best = f, bestX = x;
  return bestX;
}

// R's quantile(type = 7) of sorted values that may hold ±∞: a bound that falls on or next to an
// infinite value is that infinity; NaN when the values hold a NaN.
double quantileWithInfinities(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  for (double v : sorted)
    if (std::isnan(v)) return std::nan("");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * q;
  const size_t lo = static_cast<size_t>(std::floor(h)), hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = h - static_cast<double>(lo);
  if (std::isinf(sorted[lo]) || (frac > 0 && std::isinf(sorted[hi])))
    return std::isinf(sorted[lo]) ? sorted[lo] : sorted[hi];
  return quantileType7(sorted, q);
}

// The SRT of a refit: ±∞ where ψ never reaches the level (−∞: ψ is above it at every SNR).
double srtOrInfinity(const PsychometricParams& p, double percent) {
  if (const auto srt = speechReceptionThreshold(p, percent)) return *srt;
  return percent / 100.0 <= p.guess ? -std::numeric_limits<double>::infinity()
                                    : std::numeric_limits<double>::infinity();
}

std::optional<double> finite(double v) {
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

std::string levelText(double percent) {
  char b[32];
  std::snprintf(b, sizeof b, "%g %%", percent);
  return b;
}

// Why ψ of these parameters never equals the level.
std::string srtUndefinedReason(const PsychometricParams& p, double percent) {
  char b[200];
  if (percent / 100.0 <= p.guess)
    std::snprintf(b, sizeof b, "the guess rate γ = %.3f is at or above %s: ψ exceeds it at every SNR",
                  p.guess, levelText(percent).c_str());
  else
    std::snprintf(b, sizeof b, "the ceiling 1 − λ = %.3f is at or below %s: ψ never reaches it",
                  1.0 - p.lapse, levelText(percent).c_str());
  return b;
}

}  // namespace

PsychometricFit fitPsychometric(const std::vector<PsychometricPoint>& dataIn, bool guessFixed,
                                const PsychometricOptions& o) {
  PsychometricFit fit;
  fit.data = dataIn;
  std::sort(fit.data.begin(), fit.data.end(), [](auto& a, auto& b) { return a.snr_db < b.snr_db; });
  fit.guess_fixed = guessFixed;
  Problem prob{&fit.data, guessFixed, o.chance};
  const Bounds b = bounds(fit.data, guessFixed, o);
  const std::vector<double> x = multiStart(prob, b, fit.nll);
  fit.params = unpack(x.data(), prob);
  fit.srt_percent = o.srt_percent;
  fit.srt_db = speechReceptionThreshold(fit.params, o.srt_percent);
  if (!fit.srt_db) fit.srt_note = "SRT undefined: " + srtUndefinedReason(fit.params, o.srt_percent);
  return fit;
}

namespace {

// Parametric bootstrap: binomial counts from the fitted ψ, refitted from the MLE; returns the SRT of
// every refit (±∞ where undefined).
void bootstrap(PsychometricFit& fit, const PsychometricOptions& o, uint64_t seed, std::vector<double>& srts) {
  SplitMix64 rng(seed);
  Problem prob{nullptr, fit.guess_fixed, o.chance};
  const Bounds b = bounds(fit.data, fit.guess_fixed, o);
  std::vector<double> midpoints, slopes;
  std::vector<PsychometricPoint> sim = fit.data;
  for (int r = 0; r < o.bootstrap_resamples; ++r) {
    for (auto& d : sim) d.correct = binomial(rng, d.n, psychometric(fit.params, d.snr_db));
    prob.data = &sim;
    std::vector<double> x = {fit.params.midpoint_db, fit.params.slope_per_db, fit.params.lapse};
    if (!fit.guess_fixed) x.push_back(fit.params.guess);
    minimise(prob, b, x, false);
    midpoints.push_back(x[0]);
    slopes.push_back(x[1]);
    srts.push_back(srtOrInfinity(unpack(x.data(), prob), o.srt_percent));
  }
  fit.bootstrap_resamples = o.bootstrap_resamples;
  if (srts.empty()) return;
  std::sort(midpoints.begin(), midpoints.end());
  std::sort(slopes.begin(), slopes.end());
  fit.midpoint_lo = quantileType7(midpoints, 0.025), fit.midpoint_hi = quantileType7(midpoints, 0.975);
  fit.slope_lo = quantileType7(slopes, 0.025), fit.slope_hi = quantileType7(slopes, 0.975);
  std::vector<double> sorted = srts;
  std::sort(sorted.begin(), sorted.end());
  fit.srt_lo = finite(quantileWithInfinities(sorted, 0.025));
  fit.srt_hi = finite(quantileWithInfinities(sorted, 0.975));
  const auto undefined = std::count_if(srts.begin(), srts.end(), [](double v) { return !std::isfinite(v); });
  if (undefined > 0 && fit.srt_note.empty() && (!fit.srt_lo || !fit.srt_hi))
    fit.srt_note = std::to_string(undefined) + " of " + std::to_string(srts.size()) +
                   " bootstrap refits never reach " + levelText(o.srt_percent) +
                   ": the CI bound beyond them is undefined";
}

// SRT(reference) − SRT(condition) and its CI from the replicate differences (resample r of each).
void benefit(PsychometricFit& fit, const PsychometricFit& ref, const std::vector<double>& refSrts,
             const std::vector<double>& srts) {
  if (!fit.srt_db || !ref.srt_db) {
    fit.benefit_note =
        "benefit undefined: the SRT of " + (!ref.srt_db ? ref.condition : fit.condition) + " is undefined";
    return;
  }
  fit.benefit_db = *ref.srt_db - *fit.srt_db;
  std::vector<double> diff;
  for (size_t r = 0; r < refSrts.size() && r < srts.size(); ++r) diff.push_back(refSrts[r] - srts[r]);
  if (diff.empty()) return;
  std::sort(diff.begin(), diff.end(),
            [](double a, double b) { return std::isnan(b) ? !std::isnan(a) : a < b; });
  fit.benefit_lo = finite(quantileWithInfinities(diff, 0.025));
  fit.benefit_hi = finite(quantileWithInfinities(diff, 0.975));
  if (!fit.benefit_lo || !fit.benefit_hi)
    fit.benefit_note = "benefit CI bound undefined: bootstrap refits whose ψ never reaches the SRT level";
}

}  // namespace

std::vector<PsychometricFit> fitPsychometrics(const Design& d, const PsychometricOptions& o) {
  const auto counts = d.cellCounts();
  std::vector<PsychometricFit> fits;
  std::vector<std::vector<double>> srts;
  for (size_t c = 0; c < d.conditions.size(); ++c) {
    std::vector<PsychometricPoint> pts;
    for (size_t s = 0; s < d.snrs_db.size(); ++s) {
      const Count n = counts[static_cast<size_t>(d.cellIndex(static_cast<int>(c), static_cast<int>(s)))];
      if (n.n > 0) pts.push_back({d.snrs_db[s], n.correct, n.n});
    }
    if (pts.size() < 2) continue;
    const bool fixed = o.fixed_guess ? std::find(o.fixed_guess->begin(), o.fixed_guess->end(),
                                                 d.conditions[c]) != o.fixed_guess->end()
                                     : c == 0;
    PsychometricFit fit = fitPsychometric(pts, fixed, o);
    fit.condition = d.conditions[c];
    srts.emplace_back();
    bootstrap(fit, o, o.seed + 1000003 * (c + 1), srts.back());
    fits.push_back(std::move(fit));
  }
  if (!o.benefits || fits.empty() || fits.front().condition != d.conditions.front()) return fits;
  for (size_t k = 1; k < fits.size(); ++k) benefit(fits[k], fits[0], srts[0], srts[k]);
  return fits;
}

}  // namespace fala::analysis
