// GLMM by PIRLS + Laplace, as lme4 (Bates, Mächler, Bolker & Walker 2015,
// "Fitting linear mixed-effects models using lme4", J. Stat. Softw. 67(1);
// the GLMM deviance of their §5 / lme4's glmer with nAGQ = 1).
//
// Notation: η = Xβ + Z Λθ u with Z = [Z_subject | Z_item] (indicators) and
// Λθ = diag(θ_s I, θ_i I); u spherical. For Bernoulli y with the logit link,
// the Laplace deviance is
//   d(θ, β) = Σ dev_resid(y, μ(û)) + ‖û‖² + log det(L Lᵀ),  L Lᵀ = Λᵀ Zᵀ W Z Λ + I,
// at the û minimising Σ dev_resid + ‖u‖² (PIRLS), W = μ(1 − μ) at û.
#include "fala/analysis/glmm.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <nlopt.h>

#include "fala/core/error.h"

namespace fala::analysis {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

double twoSidedNormalP(double z) {
  if (std::isnan(z)) return std::nan("");  // Boost would throw "Random variate x is nan"
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal(), std::fabs(z)));
}

// Evaluates the Laplace deviance; keeps the last û as the next warm start.
class LaplaceDeviance {
 public:
  explicit LaplaceDeviance(const GlmmProblem& p)
      : p_(p),
        X_(Eigen::Map<const RowMatrix>(p.X.data(), static_cast<Eigen::Index>(p.rows()),
                                       static_cast<Eigen::Index>(p.cols()))),
        q_(p.subjects + p.items),
        u_(VectorXd::Zero(q_)) {}

  double operator()(double ts, double ti, const VectorXd& beta) {
    offset_ = X_ * beta;
    ts_ = ts, ti_ = ti;
    const double obj = pirls();
    buildSystem(u_, nullptr);
    const Eigen::LLT<MatrixXd> llt(H_);
    const double ldL2 = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    return obj + ldL2;
  }

  // (Xᵀ W X − Xᵀ W Z Λ (LLᵀ)⁻¹ Λᵀ Zᵀ W X)⁻¹ at the last evaluation: lme4's unscaled vcov (RX).
  MatrixXd rxVcov() {
    const Eigen::Index n = static_cast<Eigen::Index>(p_.rows()), k = X_.cols();
    MatrixXd xwx = MatrixXd::Zero(k, k), zwx = MatrixXd::Zero(q_, k);
    for (Eigen::Index t = 0; t < n; ++t) {
      const double w = weight(t);
      xwx.noalias() += w * X_.row(t).transpose() * X_.row(t);
      zwx.row(p_.subject[static_cast<size_t>(t)]) += ts_ * w * X_.row(t);
      zwx.row(p_.subjects + p_.item[static_cast<size_t>(t)]) += ti_ * w * X_.row(t);
    }
    const MatrixXd schur = xwx - zwx.transpose() * Eigen::LLT<MatrixXd>(H_).solve(zwx);
    return schur.inverse();
  }

  const VectorXd& u() const { return u_; }

 private:
  double eta(Eigen::Index t, const VectorXd& u) const {
    const size_t i = static_cast<size_t>(t);
    return offset_[t] + ts_ * u[p_.subject[i]] + ti_ * u[p_.subjects + p_.item[i]];
  }
  double weight(Eigen::Index t) const { return mu_[t] * (1.0 - mu_[t]); }

  // Σ binomial deviance residuals + ‖u‖² at u (for 0/1 data dev_resid = −2 log P(y | μ));
  // leaves μ(u) in trialMu_.
  double penalised(const VectorXd& u) {
    double dev = 0.0;
    trialMu_.resize(offset_.size());
    for (Eigen::Index t = 0; t < offset_.size(); ++t) {
      // one exp per trial: z = e^{−|η|}; μ = 1/(1+z) or z/(1+z); −log P(y) = softplus(∓η)
      const double e = eta(t, u);
      const double z = std::exp(-std::fabs(e));
      const double mu = e >= 0 ? 1.0 / (1.0 + z) : z / (1.0 + z);
      const bool y = p_.y[static_cast<size_t>(t)] > 0.5;
      const bool agrees = (e >= 0) == y;  // softplus(−η) for y = 1, softplus(η) for y = 0
      dev += 2.0 * (std::log1p(z) + (agrees ? 0.0 : std::fabs(e)));
      trialMu_[t] = mu;
    }
    return dev + u.squaredNorm();
  }

  // H = Λᵀ Zᵀ W Z Λ + I and (when g) g = Λᵀ Zᵀ (y − μ) − u at u, with μ = mu_ = μ(u).
  void buildSystem(const VectorXd& u, VectorXd* g) {
    H_.setIdentity(q_, q_);
    if (g) *g = -u;
    const int S = p_.subjects;
    for (Eigen::Index t = 0; t < offset_.size(); ++t) {
      const size_t i = static_cast<size_t>(t);
      const double mu = mu_[t];
      const double w = mu * (1.0 - mu);
      const int s = p_.subject[i], it = S + p_.item[i];
      H_(s, s) += ts_ * ts_ * w;
      H_(it, it) += ti_ * ti_ * w;
      H_(it, s) += ts_ * ti_ * w;
      if (g) {
        const double r = p_.y[i] - mu;
        (*g)[s] += ts_ * r;
        (*g)[it] += ti_ * r;
      }
    }
    H_.topRightCorner(S, p_.items) = H_.bottomLeftCorner(p_.items, S).transpose();
  }

  // Newton steps on the penalised deviance with step halving; returns its minimum.
  // Close to the minimum (Newton step below kNear) steps are taken whole: there
  // the decrease (~ step²) is below the rounding of the sum over trials, so
  // comparing objectives would stop PIRLS early, and the log-determinant term,
  // first order in û, would then put ~1e-9 of noise into the deviance — enough
  // to spoil the finite-difference Hessian (δ = 1e-4) of deriv12.
  double pirls() {
    constexpr double kNear = 1e-4, kConverged = 1e-12;
    double obj = penalised(u_);
    mu_.swap(trialMu_);
    VectorXd g, trial;
    for (int iter = 0; iter < 200; ++iter) {
      buildSystem(u_, &g);
      const VectorXd delta = Eigen::LLT<MatrixXd>(H_).solve(g);
      const double size = delta.lpNorm<Eigen::Infinity>();
      if (size < kConverged) break;
      if (size < kNear) {
        trial = u_ + delta;
        obj = penalised(trial);
        u_.swap(trial);
        mu_.swap(trialMu_);
        continue;
      }
      double step = 1.0, next = obj;
      for (int halving = 0; halving < 30; ++halving, step /= 2) {
        trial = u_ + step * delta;
        next = penalised(trial);
        if (next <= obj) break;
      }
      if (next > obj) break;  // no descent possible: converged to rounding
      u_.swap(trial);
      mu_.swap(trialMu_);
      obj = next;
      if (step * delta.lpNorm<Eigen::Infinity>() < 1e-10) break;
    }
    return obj;
  }

  const GlmmProblem& p_;
  Eigen::Map<const RowMatrix> X_;
  int q_;
  VectorXd u_, offset_, mu_, trialMu_;
  MatrixXd H_;
  double ts_ = 1.0, ti_ = 1.0;
};

// Plain logistic regression (IRLS) for the starting β.
VectorXd glmStart(const GlmmProblem& p) {
  const Eigen::Map<const RowMatrix> X(p.X.data(), static_cast<Eigen::Index>(p.rows()),
                                      static_cast<Eigen::Index>(p.cols()));
  VectorXd beta = VectorXd::Zero(X.cols());
  for (int iter = 0; iter < 50; ++iter) {
    const VectorXd eta = X * beta;
    MatrixXd xwx = MatrixXd::Zero(X.cols(), X.cols());
    VectorXd score = VectorXd::Zero(X.cols());
    for (Eigen::Index t = 0; t < X.rows(); ++t) {
      const double mu = 1.0 / (1.0 + std::exp(-eta[t]));
      const double w = std::max(mu * (1.0 - mu), 1e-10);
      xwx.noalias() += w * X.row(t).transpose() * X.row(t);
      score += (p.y[static_cast<size_t>(t)] - mu) * X.row(t).transpose();
    }
    const Eigen::LDLT<MatrixXd> ldlt(xwx);
    const VectorXd step = ldlt.solve(score);
    beta += step;
    beta = beta.cwiseMax(-30.0).cwiseMin(30.0);  // separated data: keep the start finite
    if (step.lpNorm<Eigen::Infinity>() < 1e-8) break;
  }
  return beta;
}

void checkRank(const GlmmProblem& p) {
  const Eigen::Map<const RowMatrix> X(p.X.data(), static_cast<Eigen::Index>(p.rows()),
                                      static_cast<Eigen::Index>(p.cols()));
  const Eigen::ColPivHouseholderQR<MatrixXd> qr(X);
  if (qr.rank() < X.cols())
    throw InputError({"glmm", 0, "fixed effects"},
                     "the fixed-effects design is rank deficient (a condition × SNR cell without trials?)");
}

struct Objective {
  LaplaceDeviance* dev;
  int evaluations = 0;
};

double nloptObjective(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* o = static_cast<Objective*>(data);
  ++o->evaluations;
  const VectorXd beta = Eigen::Map<const VectorXd>(x + 2, n - 2);
  return (*o->dev)(x[0], x[1], beta);
}

const char* nloptStatus(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stopval reached";
    case NLOPT_FTOL_REACHED:
      return "ftol reached";
    case NLOPT_XTOL_REACHED:
      return "xtol reached";
    case NLOPT_MAXEVAL_REACHED:
      return "maxeval reached";
    case NLOPT_MAXTIME_REACHED:
      return "maxtime reached";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff limited";
    default:
      return "failure";
  }
}

// One BOBYQA run from x with the given initial step; returns the NLopt result.
nlopt_result bobyqa(Objective& obj, std::vector<double>& x, double step, double& fmin) {
  const unsigned n = static_cast<unsigned>(x.size());
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, n);
  std::vector<double> lo(n, -1e3), hi(n, 1e3), dx(n, step);
  lo[0] = lo[1] = 0.0;  // θ ≥ 0 as in lme4
  hi[0] = hi[1] = 1e2;
  for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_initial_step(opt, dx.data());
  nlopt_set_min_objective(opt, nloptObjective, &obj);
  nlopt_set_ftol_abs(opt, 1e-9);
  nlopt_set_xtol_rel(opt, 1e-8);
  nlopt_set_maxeval(opt, 100000);  // as glmerControl(optCtrl = list(maxfun = 1e5))
  const nlopt_result r = nlopt_optimize(opt, x.data(), &fmin);
  nlopt_destroy(opt);
  return r;
}

// lme4's deriv12: central differences with delta 1e-4, clamped at the θ ≥ 0 bound.
void deriv12(LaplaceDeviance& dev, const std::vector<double>& x, double fx, VectorXd& grad, MatrixXd& hess) {
  const size_t n = x.size();
  const double delta = 1e-4;
  auto f = [&](const std::vector<double>& v) {
    return dev(v[0], v[1], Eigen::Map<const VectorXd>(v.data() + 2, static_cast<Eigen::Index>(n - 2)));
  };
  std::vector<double> up(n), dn(n);
  for (size_t j = 0; j < n; ++j) {
    up[j] = delta;
    dn[j] = (j < 2 && x[j] - delta < 0.0) ? x[j] : delta;
  }
  grad.resize(static_cast<Eigen::Index>(n));
  hess.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  auto shifted = [&](size_t i, double di, size_t j, double dj) {
    std::vector<double> v = x;
    v[i] += di;
    if (j < n) v[j] += dj;
    return f(v);
  };
  for (size_t j = 0; j < n; ++j) {
    const double fa = shifted(j, up[j], n, 0), fs = shifted(j, -dn[j], n, 0);
    const auto J = static_cast<Eigen::Index>(j);
    hess(J, J) = fa / (up[j] * up[j]) - 2 * fx / (up[j] * dn[j]) + fs / (dn[j] * dn[j]);
    grad[J] = (fa - fs) / (up[j] + dn[j]);
    for (size_t i = 0; i < j; ++i) {
      const auto I = static_cast<Eigen::Index>(i);
      const double h = shifted(i, up[i], j, up[j]) / std::pow(up[i] + up[j], 2) -
                       shifted(i, up[i], j, -dn[j]) / std::pow(up[i] + dn[j], 2) -
                       shifted(i, -dn[i], j, up[j]) / std::pow(dn[i] + up[j], 2) +
                       shifted(i, -dn[i], j, -dn[j]) / std::pow(dn[i] + dn[j], 2);
      hess(I, J) = hess(J, I) = h;
    }
  }
}

void fillEstimates(const GlmmProblem& p, const std::vector<double>& x, const MatrixXd& vHess,
                   const MatrixXd& vRx, bool useHessian, GlmmFit& fit) {
  const MatrixXd& v = useHessian ? vHess : vRx;
  for (size_t k = 0; k < p.cols(); ++k) {
    const auto K = static_cast<Eigen::Index>(k);
    GlmmTermEstimate e;
    e.term = p.terms[k];
    e.estimate = x[k + 2];
    e.se = std::sqrt(v(K, K));
    e.se_rx = std::sqrt(vRx(K, K));
    e.z = e.estimate / e.se;
    e.p = twoSidedNormalP(e.z);
    fit.fixed_effects.push_back(e);
  }
  fit.vcov.assign(p.cols(), std::vector<double>(p.cols()));
  for (size_t i = 0; i < p.cols(); ++i)
    for (size_t j = 0; j < p.cols(); ++j)
      fit.vcov[i][j] = v(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
}

void addDiagnostics(const std::vector<double>& x, GlmmFit& fit) {
  if (x[0] < 1e-4) fit.warnings.push_back("singular fit: the subject SD is at its bound 0");
  if (x[1] < 1e-4) fit.warnings.push_back("singular fit: the item SD is at its bound 0");
  for (const auto& e : fit.fixed_effects)
    if (std::fabs(e.estimate) > 10.0 || e.se > 20.0)
      fit.warnings.push_back("possible complete or quasi-complete separation: " + e.term + " = " +
                             std::to_string(e.estimate) + " (SE " + std::to_string(e.se) + ")");
  if (fit.max_abs_gradient > 1e-2)
    fit.warnings.push_back("large gradient at the optimum: " + std::to_string(fit.max_abs_gradient));
}

}  // namespace

double glmmDeviance(const GlmmProblem& p, const std::vector<double>& theta, const std::vector<double>& beta) {
  LaplaceDeviance dev(p);
  return dev(theta.at(0), theta.at(1),
             Eigen::Map<const VectorXd>(beta.data(), static_cast<Eigen::Index>(beta.size())));
}

namespace {
constexpr const char* kNotFinite =
    "the model could not be fitted: the optimiser ended where the Laplace likelihood is not a number (NaN or "
    "infinite). This happens when the data cannot identify the model: a condition or SNR answered all "
    "right or all wrong (complete separation), or too few trials per subject and item";
}  // namespace

GlmmFit fitGlmm(const GlmmProblem& p) {
  if (p.rows() == 0 || p.cols() == 0) throw InputError({"glmm"}, "no trials to fit");
  checkRank(p);
  LaplaceDeviance dev(p);
  Objective obj{&dev};
  const VectorXd start = glmStart(p);
  std::vector<double> x = {1.0, 1.0};
  x.insert(x.end(), start.data(), start.data() + start.size());
  double fmin = 0.0;
  nlopt_result r = bobyqa(obj, x, 0.2, fmin);
  const nlopt_result polish = bobyqa(obj, x, 1e-3, fmin);  // restart at the optimum: guards early stops
  if (polish > 0) r = polish;
  GlmmFit fit;
  fit.optimizer = "NLopt LN_BOBYQA";
  fit.status = nloptStatus(r);
  fit.converged = r > 0;
  fit.evaluations = obj.evaluations;
  fit.sd_subject = x[0];
  fit.sd_item = x[1];
  fit.minus2loglik = dev(x[0], x[1], Eigen::Map<const VectorXd>(x.data() + 2, start.size()));
  if (!std::isfinite(fit.minus2loglik) ||
      !std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); }))
    throw InputError({"glmm"}, kNotFinite);
  fit.aic = fit.minus2loglik + 2.0 * static_cast<double>(p.cols() + 2);
  const MatrixXd vRx = dev.rxVcov();
  VectorXd grad;
  MatrixXd hess;
  deriv12(dev, x, fit.minus2loglik, grad, hess);
  fit.max_abs_gradient = grad.lpNorm<Eigen::Infinity>();
  // lme4's vcov.merMod: V = 2 · (H⁻¹)[β, β], used when positive definite.
  const MatrixXd inv = hess.inverse();
  const auto k = static_cast<Eigen::Index>(p.cols());
  MatrixXd vHess = inv.bottomRightCorner(k, k);
  vHess = vHess + vHess.transpose().eval();
  const bool pd =
      vHess.allFinite() && Eigen::SelfAdjointEigenSolver<MatrixXd>(vHess).eigenvalues().minCoeff() > 0;
  fit.se_method = pd ? "hessian" : "rx (the finite-difference Hessian is not positive definite)";
  fillEstimates(p, x, vHess, vRx, pd, fit);
  addDiagnostics(x, fit);
  return fit;
}

namespace {

std::string gFormat(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

GlmmProblem baseProblem(const Design& d) {
  GlmmProblem p;
  p.subjects = static_cast<int>(d.subjects.size());
  p.items = static_cast<int>(d.items.size());
  p.subject = d.subject;
  p.item = d.item;
  p.y.assign(d.correct.begin(), d.correct.end());
  return p;
}

}  // namespace

GlmmProblem linearSnrProblem(const Design& d, bool interaction, double center_db, double scale_db) {
  GlmmProblem p = baseProblem(d);
  const size_t C = d.conditions.size();
  p.terms.push_back("(Intercept)");
  for (size_t c = 1; c < C; ++c) p.terms.push_back("condition" + d.conditions[c]);
  p.terms.push_back("snr_c");
  if (interaction)
    for (size_t c = 1; c < C; ++c) p.terms.push_back("condition" + d.conditions[c] + ":snr_c");
  p.X.reserve(d.trials() * p.terms.size());
  for (size_t t = 0; t < d.trials(); ++t) {
    const double x = (d.snrs_db[static_cast<size_t>(d.snr[t])] - center_db) / scale_db;
    p.X.push_back(1.0);
    for (size_t c = 1; c < C; ++c) p.X.push_back(d.condition[t] == static_cast<int>(c) ? 1.0 : 0.0);
    p.X.push_back(x);
    if (interaction)
      for (size_t c = 1; c < C; ++c) p.X.push_back(d.condition[t] == static_cast<int>(c) ? x : 0.0);
  }
  return p;
}

GlmmProblem factorSnrProblem(const Design& d) {
  GlmmProblem p = baseProblem(d);
  const size_t C = d.conditions.size(), K = d.snrs_db.size();
  p.terms.push_back("(Intercept)");
  for (size_t c = 1; c < C; ++c) p.terms.push_back("condition" + d.conditions[c]);
  for (size_t k = 1; k < K; ++k) p.terms.push_back("snr_f" + gFormat(d.snrs_db[k]));
  for (size_t k = 1; k < K; ++k)
    for (size_t c = 1; c < C; ++c)
      p.terms.push_back("condition" + d.conditions[c] + ":snr_f" + gFormat(d.snrs_db[k]));
  for (size_t t = 0; t < d.trials(); ++t) {
    const size_t ct = static_cast<size_t>(d.condition[t]), kt = static_cast<size_t>(d.snr[t]);
    p.X.push_back(1.0);
    for (size_t c = 1; c < C; ++c) p.X.push_back(ct == c ? 1.0 : 0.0);
    for (size_t k = 1; k < K; ++k) p.X.push_back(kt == k ? 1.0 : 0.0);
    for (size_t k = 1; k < K; ++k)
      for (size_t c = 1; c < C; ++c) p.X.push_back(kt == k && ct == c ? 1.0 : 0.0);
  }
  return p;
}

namespace {

std::vector<GlmmContrast> factorContrasts(const Design& d, const GlmmFit& fit) {
  std::vector<GlmmContrast> out;
  const size_t C = d.conditions.size(), K = d.snrs_db.size();
  for (size_t c = 1; c < C; ++c)
    for (size_t k = 0; k < K; ++k) {
      // log odds ratio at SNR k: β_condition + β_condition:snr_f(k) (k > 0; the lowest SNR is the baseline)
      std::vector<size_t> idx = {c};
      if (k > 0) idx.push_back(C + (K - 1) + (k - 1) * (C - 1) + (c - 1));
      GlmmContrast g;
      g.snr_db = d.snrs_db[k];
      g.condition = d.conditions[c];
      g.reference = d.conditions[0];
      double var = 0.0;
      for (size_t a : idx) {
        g.estimate += fit.fixed_effects[a].estimate;
        for (size_t b : idx) var += fit.vcov[a][b];
      }
      g.se = std::sqrt(var);
      g.z = g.estimate / g.se;
      g.p = twoSidedNormalP(g.z);
      out.push_back(g);
    }
  return out;
}

}  // namespace

namespace {

// Cells (or whole conditions) answered all right or all wrong make the logit
// coefficients unidentified: the deviance keeps falling as they grow.
std::vector<std::string> separationWarnings(const Design& d) {
  std::vector<std::string> out;
  const auto cells = d.cellCounts();
  for (size_t c = 0; c < d.conditions.size(); ++c) {
    Count total;
    std::vector<std::string> extreme;
    for (size_t s = 0; s < d.snrs_db.size(); ++s) {
      const Count n = cells[c * d.snrs_db.size() + s];
      total.correct += n.correct, total.n += n.n;
      if (n.n > 0 && (n.correct == 0 || n.correct == n.n))
        extreme.push_back(std::to_string(static_cast<int>(d.snrs_db[s])) + " dB (" +
                          (n.correct ? "all correct" : "none correct") + ")");
    }
    if (total.n > 0 && (total.correct == 0 || total.correct == total.n))
      out.push_back("complete separation: every " + d.conditions[c] + " trial is " +
                    (total.correct ? "correct" : "wrong") +
                    "; its GLMM coefficients are not identified (estimates drift to large values, huge SEs)");
    else if (!extreme.empty()) {
      std::string cellsText;
      for (const auto& e : extreme) cellsText += (cellsText.empty() ? "" : ", ") + e;
      out.push_back("quasi-complete separation in the factor-SNR model: " + d.conditions[c] + " at " +
                    cellsText);
    }
  }
  return out;
}

void collectWarnings(const char* model, const GlmmFit& fit, std::vector<std::string>& out) {
  for (const auto& w : fit.warnings) out.push_back(std::string(model) + ": " + w);
}

}  // namespace

GlmmAnalysis analyseGlmm(const Design& d) {
  GlmmAnalysis a;
  a.warnings = separationWarnings(d);
  // The three fits are independent: the linear pair runs beside the factor model.
  auto factorFit = std::async(std::launch::async, [&d] { return fitGlmm(factorSnrProblem(d)); });
  a.linear = fitGlmm(linearSnrProblem(d, true));
  a.additive = fitGlmm(linearSnrProblem(d, false));
  a.interaction.df = static_cast<int>(a.linear.fixed_effects.size() - a.additive.fixed_effects.size());
  a.interaction.chisq = std::max(0.0, a.additive.minus2loglik - a.linear.minus2loglik);
  a.interaction.p = !std::isfinite(a.interaction.chisq) ? std::nan("")
                    : a.interaction.df > 0
                        ? boost::math::cdf(boost::math::complement(boost::math::chi_squared(a.interaction.df),
                                                                   a.interaction.chisq))
                        : 1.0;
  try {
    a.factor = factorFit.get();
    a.contrasts = factorContrasts(d, *a.factor);
    collectWarnings("condition*snr_f", *a.factor, a.warnings);
  } catch (const InputError& e) {
    a.warnings.push_back(std::string("factor-SNR model skipped: ") + e.message());
  }
  collectWarnings("condition*snr_c", a.linear, a.warnings);
  collectWarnings("condition+snr_c", a.additive, a.warnings);
  return a;
}

}  // namespace fala::analysis
