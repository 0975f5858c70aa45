#include "fala/analysis/psychometric.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fala/analysis/random.h"
#include "fala/analysis/tables.h"

namespace fala::analysis {

double psychometric(const PsychometricParams& p, double x) {
  const double f = 1.0 / (1.0 + std::exp(-p.slope_per_db * (x - p.threshold_db)));
  return p.guess + (1.0 - p.guess - p.lapse) * f;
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
  return fit;
}

namespace {

// Parametric bootstrap: binomial counts from the fitted ψ, refitted from the MLE.
void bootstrap(PsychometricFit& fit, const PsychometricOptions& o, uint64_t seed,
               std::vector<double>& thresholds) {
  SplitMix64 rng(seed);
  Problem prob{nullptr, fit.guess_fixed, o.chance};
  const Bounds b = bounds(fit.data, fit.guess_fixed, o);
  std::vector<double> slopes;
  std::vector<PsychometricPoint> sim = fit.data;
  for (int r = 0; r < o.bootstrap_resamples; ++r) {
    for (auto& d : sim) d.correct = binomial(rng, d.n, psychometric(fit.params, d.snr_db));
    prob.data = &sim;
    std::vector<double> x = {fit.params.threshold_db, fit.params.slope_per_db, fit.params.lapse};
    if (!fit.guess_fixed) x.push_back(fit.params.guess);
    minimise(prob, b, x, false);
    thresholds.push_back(x[0]);
    slopes.push_back(x[1]);
  }
  fit.bootstrap_resamples = o.bootstrap_resamples;
  std::vector<double> t = thresholds;
  std::sort(t.begin(), t.end());
  std::sort(slopes.begin(), slopes.end());
  fit.threshold_lo = quantileType7(t, 0.025), fit.threshold_hi = quantileType7(t, 0.975);
  fit.slope_lo = quantileType7(slopes, 0.025), fit.slope_hi = quantileType7(slopes, 0.975);
}

}  // namespace

std::vector<PsychometricFit> fitPsychometrics(const Design& d, const PsychometricOptions& o) {
  const auto counts = d.cellCounts();
  std::vector<PsychometricFit> fits;
  std::vector<std::vector<double>> thresholds;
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
    thresholds.emplace_back();
    bootstrap(fit, o, o.seed + 1000003 * (c + 1), thresholds.back());
    fits.push_back(std::move(fit));
  }
  if (!o.benefits || fits.empty() || fits.front().condition != d.conditions.front()) return fits;
  for (size_t k = 1; k < fits.size(); ++k) {
    fits[k].benefit_db = fits[0].params.threshold_db - fits[k].params.threshold_db;
    std::vector<double> diff;
    for (size_t r = 0; r < thresholds[0].size() && r < thresholds[k].size(); ++r)
      diff.push_back(thresholds[0][r] - thresholds[k][r]);
    std::sort(diff.begin(), diff.end());
    fits[k].benefit_lo = quantileType7(diff, 0.025), fits[k].benefit_hi = quantileType7(diff, 0.975);
  }
  return fits;
}

}  // namespace fala::analysis
