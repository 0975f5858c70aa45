// K-means and the Davies-Bouldin index (§IV step 3).
#include "fala/derive/clustering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "fala/core/random.h"

namespace fala::derive {
namespace {

double dist2(const Point& a, const Point& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

// k-means++ seeding: each next centre drawn with probability ∝ D(x)².
std::vector<Point> seedCentres(const std::vector<Point>& items, int k, SplitMix64& rng) {
  std::vector<Point> c;
  c.push_back(items[rng.below(items.size())]);
  std::vector<double> d(items.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(c.size()) < k) {
    double total = 0;
    for (size_t i = 0; i < items.size(); ++i) {
      d[i] = std::min(d[i], dist2(items[i], c.back()));
      total += d[i];
    }
    if (total <= 0) {  // fewer distinct items than k: any item
      c.push_back(items[rng.below(items.size())]);
      continue;
    }
    double u = rng.uniform() * total;
    size_t pick = items.size() - 1;
    for (size_t i = 0; i < items.size(); ++i) {
      u -= d[i];
      if (u < 0) {
        pick = i;
        break;
      }
    }
    c.push_back(items[pick]);
  }
  return c;
}

}  // namespace

Clustering kMeans(const std::vector<Point>& items, int k, uint64_t seed, double scatterFloor) {
  SplitMix64 rng(seed);
  Clustering c;
  c.k = k;
  c.centroids = seedCentres(items, k, rng);
  c.label.assign(items.size(), -1);
  const size_t dim = items.front().size();
  for (int pass = 0; pass < 200; ++pass) {
    bool changed = false;
    for (size_t i = 0; i < items.size(); ++i) {
      int best = 0;
      double bd = dist2(items[i], c.centroids[0]);
      for (int j = 1; j < k; ++j) {
        const double dj = dist2(items[i], c.centroids[j]);
        if (dj < bd) {
          bd = dj;
          best = j;
        }
      }
      if (c.label[i] != best) {
        c.label[i] = best;
        changed = true;
      }
    }
    std::vector<Point> sum(k, Point(dim, 0.0));
    std::vector<int> n(k, 0);
    for (size_t i = 0; i < items.size(); ++i) {
      for (size_t d = 0; d < dim; ++d) sum[c.label[i]][d] += items[i][d];
      ++n[c.label[i]];
    }
    for (int j = 0; j < k; ++j) {
      if (n[j] == 0) {  // an emptied cluster takes the item farthest from its centre
        size_t far = 0;
        double fd = -1;
        for (size_t i = 0; i < items.size(); ++i) {
          const double di = dist2(items[i], c.centroids[c.label[i]]);
          if (di > fd) {
            fd = di;
            far = i;
          }
        }
        c.centroids[j] = items[far];
        c.label[far] = j;
        changed = true;
        continue;
      }
      for (size_t d = 0; d < dim; ++d) c.centroids[j][d] = sum[j][d] / n[j];
    }
    if (!changed) break;
  }
  c.sse = 0;
  for (size_t i = 0; i < items.size(); ++i) c.sse += dist2(items[i], c.centroids[c.label[i]]);
  c.daviesBouldin = k >= 2 ? daviesBouldin(items, c, scatterFloor) : 0.0;
  return c;
}

double daviesBouldin(const std::vector<Point>& items, const Clustering& c, double scatterFloor) {
  std::vector<double> s(c.k, 0.0);
  std::vector<int> n(c.k, 0);
  for (size_t i = 0; i < items.size(); ++i) {
    s[c.label[i]] += std::sqrt(dist2(items[i], c.centroids[c.label[i]]));
    ++n[c.label[i]];
  }
  for (int j = 0; j < c.k; ++j) s[j] = std::max(scatterFloor, n[j] ? s[j] / n[j] : 0.0);
  double total = 0;
  for (int i = 0; i < c.k; ++i) {
    double worst = 0;
    for (int j = 0; j < c.k; ++j) {
      if (i == j) continue;
      const double m = std::sqrt(dist2(c.centroids[i], c.centroids[j]));
      worst = std::max(worst, m > 0 ? (s[i] + s[j]) / m : std::numeric_limits<double>::infinity());
    }
    total += worst;
  }
  return total / c.k;
}

ClusterSearch searchClusters(const std::vector<Point>& items, int kMin, int kMax, int restarts, uint64_t seed,
                             double oneCluster_mm) {
  ClusterSearch out;
  const int n = static_cast<int>(items.size());
  const size_t dim = items.empty() ? 0 : items.front().size();
  Point mean(dim, 0.0);
  for (const auto& x : items)
    for (size_t d = 0; d < dim; ++d) mean[d] += x[d] / n;
  double farthest = 0;
  for (const auto& x : items) farthest = std::max(farthest, std::sqrt(dist2(x, mean) / double(dim)));
  auto one = [&](const std::string& why) {
    out.chosen.k = 1;
    out.chosen.label.assign(items.size(), 0);
    out.chosen.centroids = {mean};
    out.chosen.sse = 0;
    for (const auto& x : items) out.chosen.sse += dist2(x, mean);
    out.rule = why;
  };
  const int lo = std::max(2, kMin), hi = std::min(kMax, n - 1);
  // The K-means runs are made even when K = 1 wins, so the DB-against-K table is complete.
  double bestDb = std::numeric_limits<double>::infinity();
  for (int k = lo; k <= hi; ++k) {
    KResult kr{k, std::numeric_limits<double>::infinity(), 0};
    for (int r = 0; r < restarts; ++r) {
      const uint64_t s = SplitMix64(seed ^ (uint64_t(k) << 32) ^ uint64_t(r) * 0x9E3779B97F4A7C15ull).next();
      Clustering c = kMeans(items, k, s, oneCluster_mm * std::sqrt(double(dim)));
      if (c.daviesBouldin < kr.bestDaviesBouldin) {
        kr.bestDaviesBouldin = c.daviesBouldin;
        kr.sse = c.sse;
      }
      if (c.daviesBouldin < bestDb) {
        bestDb = c.daviesBouldin;
        out.chosen = std::move(c);
      }
    }
    out.perK.push_back(kr);
  }
  char buf[160];
  if (n < 3) {
    one(n == 0 ? "no items" : "fewer than 3 contexts: one viseme (the DB index needs K >= 2 and K < n)");
  } else if (kMin <= 1 && farthest <= oneCluster_mm) {
    std::snprintf(buf, sizeof buf,
                  "one viseme: every context within %.2f mm RMS per coordinate of the mean (limit %.2f mm)",
                  farthest, oneCluster_mm);
    one(buf);
  } else if (out.perK.empty()) {
    one("no K in the range fits " + std::to_string(n) + " contexts: one viseme");
  } else {
    std::snprintf(buf, sizeof buf,
                  "K = %d: smallest Davies-Bouldin index %.3f over %d restarts per K in %d..%d", out.chosen.k,
                  out.chosen.daviesBouldin, restarts, lo, hi);
    out.rule = buf;
  }
  return out;
}

}  // namespace fala::derive
