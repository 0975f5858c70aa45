#include "fala/analysis/significance.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "fala/analysis/tables.h"

namespace fala::analysis {

namespace {

namespace bm = boost::math;

// Average ranks of values (R's rank(ties.method = "average")); also the tie group sizes.
std::vector<double> averageRanks(const std::vector<double>& v, std::vector<int>* tieSizes) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> ranks(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double r = (static_cast<double>(i + j) + 2.0) / 2.0;  // ranks are 1-based
    for (size_t k = i; k <= j; ++k) ranks[order[k]] = r;
    if (tieSizes) tieSizes->push_back(static_cast<int>(j - i + 1));
    i = j + 1;
  }
  return ranks;
}

// P(V ≤ q) of the signed-rank statistic for n untied ranks (R's psignrank).
double signrankCdf(double q, int n) {
  const int maxSum = n * (n + 1) / 2;
  if (q < 0) return 0.0;
  if (q >= maxSum) return 1.0;
  std::vector<double> ways(static_cast<size_t>(maxSum) + 1,
                           0.0);  // subsets of 1..k by sum (exact below 2^53)
  ways[0] = 1.0;
  for (int k = 1; k <= n; ++k)
    for (int s = maxSum; s >= k; --s) ways[static_cast<size_t>(s)] += ways[static_cast<size_t>(s - k)];
  double below = 0.0;
  for (int s = 0; s <= static_cast<int>(std::floor(q + 1e-7)); ++s) below += ways[static_cast<size_t>(s)];
  return below / std::ldexp(1.0, n);
}

double upperNormal(double z) {
  return bm::cdf(bm::complement(bm::normal(), z));
}
double lowerNormal(double z) {
  return bm::cdf(bm::normal(), z);
}

}  // namespace

TestResult wilcoxonSignedRank(const std::vector<double>& differences) {
  std::vector<double> x;
  for (double d : differences)
    if (d != 0.0) x.push_back(d);
  const bool zeroes = x.size() != differences.size();
  TestResult r;
  r.n = static_cast<int>(x.size());
  const double n = static_cast<double>(x.size());
  std::vector<double> absx(x.size());
  std::transform(x.begin(), x.end(), absx.begin(), [](double d) { return std::fabs(d); });
  std::vector<int> ties;
  const std::vector<double> ranks = averageRanks(absx, &ties);
  for (size_t i = 0; i < x.size(); ++i)
    if (x[i] > 0) r.statistic += ranks[i];
  const bool tied = std::any_of(ties.begin(), ties.end(), [](int t) { return t > 1; });
  if (r.n == 0) {
    r.method = "undefined: all differences are zero";
    return r;
  }
  if (n < 50 && !tied && !zeroes) {
    r.method = "exact";
    const double p = r.statistic > n * (n + 1) / 4 ? 1.0 - signrankCdf(r.statistic - 1, r.n)
                                                   : signrankCdf(r.statistic, r.n);
    r.p = std::min(2.0 * p, 1.0);
    return r;
  }
  r.method = "normal approximation (tie + continuity corrected)";
  double tieSum = 0.0;
  for (int t : ties) tieSum += static_cast<double>(t) * t * t - t;
  const double sigma = std::sqrt(n * (n + 1) * (2 * n + 1) / 24.0 - tieSum / 48.0);
  double z = r.statistic - n * (n + 1) / 4.0;
  const double correction = z > 0 ? 0.5 : (z < 0 ? -0.5 : 0.0);
  z = (z - correction) / sigma;
  r.p = 2.0 * std::min(lowerNormal(z), upperNormal(z));
  return r;
}

TestResult pairedTTest(const std::vector<double>& d) {
  TestResult r;
  r.n = static_cast<int>(d.size());
  r.method = "paired t";
  if (d.size() < 2) {
    r.method = "undefined: fewer than 2 pairs";
    return r;
  }
  const double n = static_cast<double>(d.size());
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / n;
  double ss = 0.0;
  for (double v : d) ss += (v - mean) * (v - mean);
  const double se = std::sqrt(ss / (n - 1) / n);
  r.estimate = mean;
  r.df = n - 1;
  // R refuses data whose standard error is below 10 machine epsilons of the mean.
  if (!(se > 10 * std::numeric_limits<double>::epsilon() * std::fabs(mean)) || se == 0.0) {
    r.method = "undefined: the differences are constant";
    return r;
  }
  r.statistic = mean / se;
  r.p = 2.0 * bm::cdf(bm::complement(bm::students_t(n - 1), std::fabs(r.statistic)));
  return r;
}

TestResult mcnemarTest(int b, int c) {
  TestResult r;
  r.n = b + c;
  r.estimate = b + c;
  r.df = 1;
  if (b + c == 0) {
    r.method = "undefined: no discordant pairs";
    return r;
  }
  r.method = "continuity corrected";
  const double diff = std::fabs(static_cast<double>(b - c)) - 1.0;
  r.statistic = diff * diff / (b + c);
  r.p = bm::cdf(bm::complement(bm::chi_squared(1.0), r.statistic));
  return r;
}

TestResult binomialTest(int x, int n, double p) {
  TestResult r;
  r.n = n;
  r.statistic = x;
  r.estimate = n;
  r.method = "exact";
  if (n == 0) {
    r.method = "undefined: no discordant pairs";
    return r;
  }
  const bm::binomial dist(n, p);
  const double d = bm::pdf(dist, x);
  const double m = n * p;
  const double relErr = 1.0 + 1e-7;
  auto pbinom = [&](int k) { return k < 0 ? 0.0 : (k >= n ? 1.0 : bm::cdf(dist, k)); };
  auto upper = [&](int k) {
    return k < 0 ? 1.0 : (k >= n ? 0.0 : bm::cdf(bm::complement(dist, k)));
  };  // P(X > k)
  double pv;
  if (x == m) {
    pv = 1.0;
  } else if (x < m) {
    int y = 0;
    for (int i = static_cast<int>(std::ceil(m)); i <= n; ++i) y += bm::pdf(dist, i) <= d * relErr ? 1 : 0;
    pv = pbinom(x) + upper(n - y);
  } else {
    int y = 0;
    for (int i = 0; i <= static_cast<int>(std::floor(m)); ++i) y += bm::pdf(dist, i) <= d * relErr ? 1 : 0;
    pv = pbinom(y - 1) + upper(x - 1);
  }
  r.p = std::min(1.0, pv);
  return r;
}

std::vector<std::optional<double>> holmAdjust(const std::vector<std::optional<double>>& p) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < p.size(); ++i)
    if (p[i]) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return *p[a] < *p[b]; });
  std::vector<std::optional<double>> out(p.size());
  const double m = static_cast<double>(idx.size());
  double running = 0.0;
  for (size_t k = 0; k < idx.size(); ++k) {
    running = std::max(running, (m - static_cast<double>(k)) * *p[idx[k]]);
    out[idx[k]] = std::min(1.0, running);
  }
  return out;
}

namespace {

struct SubjectValues {
  std::vector<double> wilcoxon, rauDiff;
  std::vector<std::string> missing;
};

SubjectValues subjectValues(const Design& d, const std::vector<std::vector<Count>>& counts, int cond,
                            int snr) {
  SubjectValues v;
  const int kc = d.cellIndex(cond, snr), kr = d.cellIndex(0, snr);
  std::vector<std::pair<Count, Count>> pairs;
  bool balanced = true;
  for (size_t s = 0; s < counts.size(); ++s) {
    const Count c = counts[s][static_cast<size_t>(kc)], r = counts[s][static_cast<size_t>(kr)];
    if (c.n == 0 || r.n == 0) {
      if (c.n + r.n > 0) v.missing.push_back(d.subjects[s]);
      continue;
    }
    if (!pairs.empty() && (c.n != pairs.front().first.n || r.n != pairs.front().second.n || c.n != r.n))
      balanced = false;
    pairs.emplace_back(c, r);
  }
  for (const auto& [c, r] : pairs) {
    v.wilcoxon.push_back(balanced ? c.correct - r.correct : c.proportion() - r.proportion());
    v.rauDiff.push_back(rau(c.correct, c.n) - rau(r.correct, r.n));
  }
  return v;
}

// Discordant trial pairs (same subject, SNR, item): b = reference right only, c = condition right only.
std::pair<int, int> discordantPairs(const Design& d, int cond, int snr) {
  std::map<std::pair<int, int>, std::pair<int, int>>
      cells;  // (subject, item) → (ref correct+1, cond correct+1)
  for (size_t i = 0; i < d.trials(); ++i) {
    if (d.snr[i] != snr || (d.condition[i] != 0 && d.condition[i] != cond)) continue;
    auto& slot = cells[{d.subject[i], d.item[i]}];
    (d.condition[i] == 0 ? slot.first : slot.second) = d.correct[i] + 1;
  }
  int b = 0, c = 0;
  for (const auto& [key, v] : cells) {
    if (v.first == 0 || v.second == 0) continue;
    b += (v.first == 2 && v.second == 1) ? 1 : 0;
    c += (v.first == 1 && v.second == 2) ? 1 : 0;
  }
  return {b, c};
}

}  // namespace

PairedTests runPairedTests(const Design& d) {
  PairedTests out;
  const auto counts = d.subjectCellCounts();
  if (d.conditions.size() < 2)
    out.notes.push_back("paired tests skipped: only the reference condition is present");
  for (int c = 1; c < static_cast<int>(d.conditions.size()); ++c)
    for (int s = 0; s < static_cast<int>(d.snrs_db.size()); ++s) {
      const SubjectValues v = subjectValues(d, counts, c, s);
      PairedTestEntry e;
      e.snr_db = d.snrs_db[static_cast<size_t>(s)];
      e.condition = d.conditions[static_cast<size_t>(c)];
      e.reference = d.conditions[0];
      if (!v.missing.empty()) {
        e.note = std::to_string(v.missing.size()) + " subject(s) without both cells left out";
        out.notes.push_back(e.condition + " vs " + e.reference + " at " + std::to_string(e.snr_db) +
                            " dB: " + e.note);
      }
      if (v.wilcoxon.empty()) continue;
      e.test = kWilcoxon;
      e.result = wilcoxonSignedRank(v.wilcoxon);
      out.entries.push_back(e);
      e.test = kTTestRau;
      e.result = pairedTTest(v.rauDiff);
      out.entries.push_back(e);
      const auto [b, cc] = discordantPairs(d, c, s);
      e.supplementary = true;
      e.note = "trial-level: ignores the clustering of trials within subjects";
      e.test = kMcNemar;
      e.result = mcnemarTest(b, cc);
      out.entries.push_back(e);
      e.test = kSignTest;
      e.result = binomialTest(cc, b + cc);
      out.entries.push_back(e);
    }
  for (const char* family : {kWilcoxon, kTTestRau, kMcNemar, kSignTest}) {
    std::vector<size_t> idx;
    std::vector<std::optional<double>> p;
    for (size_t i = 0; i < out.entries.size(); ++i)
      if (out.entries[i].test == family) idx.push_back(i), p.push_back(out.entries[i].result.p);
    const auto adj = holmAdjust(p);
    for (size_t k = 0; k < idx.size(); ++k) out.entries[idx[k]].p_holm = adj[k];
  }
  return out;
}

}  // namespace fala::analysis
