// §IV step 1: "For each point trajectory, it was calculated the dimension that
// suffers the largest variation (x, y or z), that is, the dominant direction,
// and the instant of derivative zero in the trajectory associated to this
// direction. [...] The instants of derivative zero in the dominant direction
// were then associated also to the other dimensions". The dominant direction is
// taken here as the principal component of the point's motion (a coordinate
// axis when the motion is along one), which the paper's axis choice is the
// special case of.
#include <algorithm>
#include <cmath>
#include <limits>

#include "fala/derive/derive.h"
#include "linear_algebra.h"

namespace fala::derive {
namespace {

constexpr double kSkipCost = 9.0;        // a token without a candidate instant (in normalised² units)
constexpr double kSpeedWeight = 4.0;     // penalty on the 3-D speed left at a crossing
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Savitzky–Golay (1964) quadratic fits over ±h samples: smoothed value and
/// first derivative (per second) of one coordinate; NaN where the window has a gap.
void savitzkyGolay(const std::vector<double>& x, int h, double rate, std::vector<double>& value,
                   std::vector<double>& slope) {
  const size_t n = x.size();
  value.assign(n, kNaN);
  slope.assign(n, kNaN);
  const double hh = h;
  // Quadratic smoothing weights (3(3h²+3h−1) − 15k²) / ((2h+1)(4h²+4h−3)); slope k / Σk².
  const double norm = (2 * hh + 1) * (4 * hh * hh + 4 * hh - 3);
  double sumK2 = 0;
  for (int k = -h; k <= h; ++k) sumK2 += double(k) * k;
  std::vector<double> w(2 * h + 1);
  for (int k = -h; k <= h; ++k) w[k + h] = (3 * (3 * hh * hh + 3 * hh - 1) - 15.0 * k * k) / norm;
  for (size_t i = static_cast<size_t>(h); i + h < n; ++i) {
    double v = 0, s = 0;
    bool ok = true;
    for (int k = -h; k <= h; ++k) {
      const double xi = x[i + k];
      if (std::isnan(xi)) {
        ok = false;
        break;
      }
      v += w[k + h] * xi;
      s += k * xi;
    }
    if (!ok) continue;
    value[i] = v;
    slope[i] = s / sumK2 * rate;
  }
}

struct Candidate {
  double t_s;
  double cost;  // before the distance term
};

/// The dominant direction (unit principal component) of positions pos[a..b].
glm::dvec3 principalDirection(const std::array<std::vector<double>, 3>& pos, size_t a, size_t b) {
  glm::dvec3 mean(0.0);
  const double n = static_cast<double>(b - a + 1);
  for (size_t k = a; k <= b; ++k) mean += glm::dvec3(pos[0][k], pos[1][k], pos[2][k]) / n;
  SymmetricMatrix c(3);
  for (int u = 0; u < 3; ++u)
    for (int v = u; v < 3; ++v) {
      double s = 0;
      for (size_t k = a; k <= b; ++k) s += (pos[u][k] - mean[u]) * (pos[v][k] - mean[v]);
      c.set(u, v, s / n);
    }
  const auto [values, vectors] = symmetricEigen(c);
  size_t best = 0;
  for (size_t i = 1; i < 3; ++i)
    if (values[i] > values[best]) best = i;
  glm::dvec3 d(vectors[best][0], vectors[best][1], vectors[best][2]);
  int big = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(d[i]) > std::abs(d[big])) big = i;
  return d[big] < 0 ? -d : d;
}

}  // namespace

void tokenTargets(const Recording& rec, size_t index, const visemes::VisemeModel& base,
                  const DeriveOptions& options, std::vector<TokenTarget>& out) {
  const Tracks& tr = rec.tracks;
  const auto& phones = rec.transcription.phones;
  const size_t n = tr.size();
  const int h = std::max(2, static_cast<int>(std::lround(options.smoothing_s * tr.rate_hz)));
  // Smoothed displacement from rest and velocity, per point and axis.
  std::array<std::array<std::vector<double>, 3>, 4> pos, vel;
  {
    std::vector<double> raw(n);
    for (int p = 0; p < 4; ++p)
      for (int a = 0; a < 3; ++a) {
        for (size_t k = 0; k < n; ++k) raw[k] = tr.points[k][p][a] - rec.restPosition[p][a];
        savitzkyGolay(raw, h, tr.rate_hz, pos[p][a], vel[p][a]);
      }
  }
  auto sampleAt = [&](double t) { return (t - tr.t0_s) * tr.rate_hz; };
  auto interp = [&](const std::vector<double>& v, double t) {
    const double f = sampleAt(t);
    const size_t k = static_cast<size_t>(std::clamp(std::floor(f), 0.0, double(n - 2)));
    const double u = f - double(k);
    return v[k] * (1 - u) + v[k + 1] * u;
  };

  const size_t first = out.size();
  // Tokens: every non-pause phone.
  struct Work {
    size_t token;
    size_t a, b;  // window, sample indices
    std::array<std::vector<Candidate>, 4> cand;
  };
  std::vector<Work> work;
  for (size_t i = 0; i < phones.size(); ++i) {
    const auto& ph = phones[i];
    if (ph.isPause()) continue;
    TokenTarget tok;
    tok.recording = index;
    tok.phoneIndex = i;
    tok.phone = ph.ipa;
    tok.start_s = ph.start_s;
    tok.end_s = ph.end_s;
    tok.group = base.groupOf(ph.ipa);
    if (tok.group.empty()) {
      tok.excluded = "phone [" + ph.ipa + "] has no group in the base model";
      out.push_back(tok);
      continue;
    }
    const std::string kind = base.viseme(base.choose(phones, i).viseme).kind;
    if (kind == "vocalic") {
      auto side = [&](long j) {
        if (j < 0 || j >= static_cast<long>(phones.size()) || phones[j].isPause()) return std::string("#");
        const std::string g = base.groupOf(phones[j].ipa);
        return g.empty() ? std::string("?") : g;
      };
      tok.context = side(static_cast<long>(i) - 1) + "|" + side(static_cast<long>(i) + 1);
    } else {
      tok.context = base.choose(phones, i).context;
    }
    const double dur = ph.duration_s();
    const double dPrev = i > 0 ? std::min(phones[i - 1].duration_s(), 2 * dur) : 0.0;
    const double dNext = i + 1 < phones.size() ? std::min(phones[i + 1].duration_s(), 2 * dur) : 0.0;
    const double w0 = std::max(tr.t0_s, ph.start_s - 0.5 * dPrev), w1 = std::min(tr.end_s(), ph.end_s + 0.5 * dNext);
    Work w{out.size(), static_cast<size_t>(std::max(0.0, std::ceil(sampleAt(w0)))),
           static_cast<size_t>(std::min(double(n - 1), std::floor(sampleAt(w1)))), {}};
    if (w.b < w.a + 4) {
      tok.excluded = "shorter than 4 samples with its neighbourhood";
      out.push_back(tok);
      continue;
    }
    bool gap = false;
    for (size_t k = w.a; k <= w.b && !gap; ++k)
      for (int p = 0; p < 4 && !gap; ++p) gap = std::isnan(pos[p][0][k]);
    if (gap) {
      tok.excluded = "a long gap (or the recording's edge) in its neighbourhood";
      out.push_back(tok);
      continue;
    }
    for (int p = 0; p < 4; ++p) {
      const glm::dvec3 d = principalDirection(pos[p], w.a, w.b);
      tok.direction[p] = d;
      double vmax = 0;
      for (size_t k = w.a; k <= w.b; ++k)
        vmax = std::max(vmax, std::hypot(vel[p][0][k], vel[p][1][k], vel[p][2][k]));
      auto proj = [&](size_t k) { return d.x * vel[p][0][k] + d.y * vel[p][1][k] + d.z * vel[p][2][k]; };
      for (size_t k = w.a; k < w.b; ++k) {
        const double u0 = proj(k), u1 = proj(k + 1);
        if (!(u0 > 0 && u1 <= 0) && !(u0 < 0 && u1 >= 0)) continue;
        const double f = u0 / (u0 - u1);
        const double t = tr.time(k) + f / tr.rate_hz;
        const double sp = std::hypot(vel[p][0][k] * (1 - f) + vel[p][0][k + 1] * f,
                                     vel[p][1][k] * (1 - f) + vel[p][1][k + 1] * f,
                                     vel[p][2][k] * (1 - f) + vel[p][2][k + 1] * f);
        const double ratio = vmax > 0 ? sp / vmax : 0;
        w.cand[p].push_back({t, kSpeedWeight * ratio * ratio});
      }
    }
    out.push_back(tok);
    work.push_back(std::move(w));
  }
  // Per point, one instant per token with times increasing along the
  // utterance (dynamic programming): a zero crossing belongs to one target,
  // so a neighbour's target is not taken for this one.
  for (int p = 0; p < 4; ++p) {
    const size_t m = work.size();
    std::vector<std::vector<double>> cost(m), times(m);
    std::vector<std::vector<int>> from(m);
    for (size_t j = 0; j < m; ++j) {
      const TokenTarget& tok = out[work[j].token];
      const double mid = 0.5 * (tok.start_s + tok.end_s), dur = tok.end_s - tok.start_s;
      const auto& c = work[j].cand[p];
      const size_t nc = c.size() + 1;  // the last choice: no instant
      cost[j].assign(nc, 0.0);
      times[j].assign(nc, kNaN);
      from[j].assign(nc, -1);
      for (size_t ci = 0; ci < nc; ++ci) {
        double own = kSkipCost;
        if (ci < c.size()) {
          const double z = (c[ci].t_s - mid) / dur;
          own = z * z + c[ci].cost;
          times[j][ci] = c[ci].t_s;
        }
        double best = 0;
        int arg = -1;
        if (j > 0) {
          best = std::numeric_limits<double>::infinity();
          for (size_t pi = 0; pi < cost[j - 1].size(); ++pi) {
            const double tp = times[j - 1][pi];
            if (ci < c.size() && !std::isnan(tp) && tp >= c[ci].t_s) continue;
            if (cost[j - 1][pi] < best) {
              best = cost[j - 1][pi];
              arg = static_cast<int>(pi);
            }
          }
        }
        cost[j][ci] = own + best;
        from[j][ci] = arg;
      }
    }
    if (m == 0) continue;
    int ci = static_cast<int>(std::min_element(cost[m - 1].begin(), cost[m - 1].end()) - cost[m - 1].begin());
    for (size_t j = m; j-- > 0;) {
      TokenTarget& tok = out[work[j].token];
      const double t = times[j][ci];
      if (!std::isnan(t)) {
        tok.found[p] = true;
        tok.instant_s[p] = t;
        tok.instantNorm[p] = (t - tok.start_s) / (tok.end_s - tok.start_s);
        for (int a = 0; a < 3; ++a) tok.target.p[p][a] = interp(pos[p][a], t);
      }
      ci = from[j][ci];
    }
  }
  for (size_t j = first; j < out.size(); ++j) {
    TokenTarget& tok = out[j];
    if (!tok.excluded.empty()) continue;
    for (int p = 0; p < 4; ++p)
      if (!tok.found[p]) {
        tok.excluded = "no zero-velocity instant of P" + std::to_string(p + 1) + " near the segment";
        break;
      }
  }
}

}  // namespace fala::derive
