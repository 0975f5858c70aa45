// K-means with seeded restarts and the Davies-Bouldin index (§IV: "we
// systematically varied the target number of clusters, run the K-Means
// algorithm 40 times starting from different initial partitions and selected
// the clustering result with the smallest Davies-Boulding index").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fala::derive {

using Point = std::vector<double>;

struct Clustering {
  int k = 0;
  std::vector<int> label;  ///< cluster of each item, 0..k-1
  std::vector<Point> centroids;
  double sse = 0;            ///< within-cluster sum of squares
  double daviesBouldin = 0;  ///< DB index (Davies & Bouldin 1979); 0 for k = 1
};

/// Lloyd's K-means from a k-means++ start (Arthur & Vassilvitskii 2007) drawn
/// with SplitMix64(seed); iterates until no label changes (at most 200 passes).
/// `scatterFloor` is passed to daviesBouldin().
Clustering kMeans(const std::vector<Point>& items, int k, uint64_t seed, double scatterFloor = 0);

/// Davies & Bouldin (1979): mean over clusters of max_j (S_i + S_j) / M_ij,
/// S = mean Euclidean distance of a cluster's items to its centroid,
/// M = distance between centroids. Requires k >= 2. A scatter S below
/// `scatterFloor` counts as scatterFloor: the index scores a cluster of one
/// item (S = 0) as perfectly compact, so without a floor at the measurement's
/// resolution it prefers splitting contexts that are equal within that resolution.
double daviesBouldin(const std::vector<Point>& items, const Clustering& c, double scatterFloor = 0);

/// One K of a search.
struct KResult {
  int k = 0;
  double bestDaviesBouldin = 0;  ///< smallest DB over the restarts
  double sse = 0;                ///< of that run
};

struct ClusterSearch {
  Clustering chosen;
  std::vector<KResult> perK;  ///< every K tried (>= 2)
  std::string rule;           ///< why this K
};

/// K from kMin..kMax (clipped to 2..n-1), `restarts` runs each with seeds
/// derived from `seed`; the run with the smallest DB over all is chosen.
/// K = 1 (one viseme) when kMin <= 1 and no item lies farther than
/// oneCluster_mm RMS per coordinate from the mean, or when n < 3. The DB
/// scatter floor is oneCluster_mm RMS per coordinate (× sqrt(dim)).
ClusterSearch searchClusters(const std::vector<Point>& items, int kMin, int kMax, int restarts, uint64_t seed,
                             double oneCluster_mm);

}  // namespace fala::derive
