// Binomial GLMM with crossed random intercepts for subjects and items,
//   correct ~ condition * snr_c + (1|subject) + (1|item),  snr_c = (snr_db + 12) / 6,
// fitted as lme4's glmer does with nAGQ = 1 (Bates et al. 2015): the Laplace
// approximation of the deviance, with u (spherical random effects, b = Λθ u)
// found by penalised iteratively reweighted least squares (PIRLS) for each
// (θ, β), and BOBYQA (NLopt LN_BOBYQA) over θ (the random-effect SDs) and β
// together — lme4's second optimisation stage.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fala/analysis/design.h"

namespace fala::analysis {

/// The data of one model: a dense fixed-effects matrix and the grouping indices.
struct GlmmProblem {
  std::vector<std::string> terms;  ///< column names of X, R's model.matrix names
  std::vector<double> X;           ///< row-major, trials × terms
  std::vector<double> y;           ///< 0/1
  std::vector<int> subject, item;  ///< per trial, 0-based
  int subjects = 0, items = 0;
  size_t rows() const { return y.size(); }
  size_t cols() const { return terms.size(); }
};

struct GlmmTermEstimate {
  std::string term;
  double estimate = 0.0;
  double se = 0.0;     ///< from the finite-difference Hessian of the deviance over (θ, β) (lme4's default)
  double se_rx = 0.0;  ///< from the PIRLS information at the optimum θ (lme4's fallback, use.hessian = FALSE)
  double z = 0.0;      ///< estimate / se
  double p = 1.0;      ///< two-sided normal (Wald) p
};

struct GlmmFit {
  std::vector<GlmmTermEstimate> fixed_effects;
  std::vector<std::vector<double>> vcov;  ///< of β, Hessian based (rx based when the Hessian is not PD)
  double sd_subject = 0.0, sd_item = 0.0;
  double minus2loglik = 0.0;  ///< Laplace deviance: Σ binomial deviance residuals + ‖u‖² + log|L_θ|²
  double aic = 0.0;           ///< minus2loglik + 2 (terms + 2)
  int evaluations = 0;        ///< deviance evaluations of the optimiser
  std::string optimizer;      ///< "NLopt LN_BOBYQA"
  std::string status;         ///< NLopt's return code
  bool converged = false;
  double max_abs_gradient = 0.0;      ///< of the deviance at the optimum (central differences)
  std::string se_method;              ///< "hessian" or "rx (Hessian not positive definite)"
  std::vector<std::string> warnings;  ///< singular fit, possible separation, …
};

/// Fits the model. Throws InputError when the problem is empty or X is rank deficient.
GlmmFit fitGlmm(const GlmmProblem& problem);

/// The Laplace deviance at (θ, β) (θ = {θ_subject, θ_item}); exposed for tests.
double glmmDeviance(const GlmmProblem& problem, const std::vector<double>& theta,
                    const std::vector<double>& beta);

/// correct ~ condition * snr_c (interaction = true) or condition + snr_c, snr_c = (snr_db − center) / scale.
GlmmProblem linearSnrProblem(const Design& design, bool interaction, double center_db = -12.0,
                             double scale_db = 6.0);

/// correct ~ condition * snr_f with snr_f the SNR as a factor (lowest SNR the baseline);
/// term names "snr_f<dB>" and "condition<C>:snr_f<dB>" (as R names factor(snr_db) columns).
GlmmProblem factorSnrProblem(const Design& design);

struct GlmmContrast {
  double snr_db = 0.0;
  std::string condition, reference;
  double estimate = 0.0, se = 0.0, z = 0.0, p = 1.0;  ///< log odds ratio vs the reference at this SNR
};

struct LikelihoodRatioTest {
  double chisq = 0.0;
  int df = 0;
  double p = 1.0;
};

struct GlmmAnalysis {
  GlmmFit linear;    ///< condition * snr_c
  GlmmFit additive;  ///< condition + snr_c (for the interaction test)
  LikelihoodRatioTest interaction;
  std::optional<GlmmFit> factor;  ///< condition * snr_f
  std::vector<GlmmContrast> contrasts;
  double snr_center_db = -12.0, snr_scale_db = 6.0;
  std::vector<std::string> warnings;
};

/// The three models, the per-SNR contrasts and the interaction test.
GlmmAnalysis analyseGlmm(const Design& design);

}  // namespace fala::analysis
