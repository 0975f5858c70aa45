// Descriptive tables: percent correct per condition × SNR with Wilson and
// subject-cluster bootstrap intervals, per subject and per item, RAU, gains.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fala/analysis/design.h"

namespace fala::analysis {

struct Interval {
  double lo = 0.0, hi = 0.0;
};

/// Wilson (1927) score interval for x of n at confidence `level` (no continuity
/// correction; R's prop.test(x, n, correct = FALSE)$conf.int). n must be > 0.
Interval wilsonInterval(int x, int n, double level = 0.95);

/// Rationalized arcsine units (Studebaker 1985) of x correct out of n:
/// θ = asin √(x/(n+1)) + asin √((x+1)/(n+1)) (radians), RAU = (146/π)·θ − 23.
double rau(int x, int n);

/// R's quantile(type = 7) of sorted values at probability p.
double quantileType7(const std::vector<double>& sorted, double p);

struct PercentCorrectRow {
  std::string condition;
  double snr_db = 0.0;
  Count count;
  double percent = 0.0;
  Interval wilson;     ///< percent
  Interval bootstrap;  ///< percent; subject-cluster percentile interval
  double rau = 0.0;    ///< of the pooled count
  int subjects = 0;    ///< subjects with at least one trial in the cell
};

/// One subject's cell. No bootstrap interval: a subject-cluster resample of one subject is that subject.
struct SubjectRow {
  std::string subject, condition;
  double snr_db = 0.0;
  Count count;
  double percent = 0.0, rau = 0.0;
  Interval wilson;  ///< percent
};

/// One item's cell, pooled over subjects.
struct ItemRow {
  std::string item, condition;
  double snr_db = 0.0;
  Count count;
  double percent = 0.0, rau = 0.0;
  Interval wilson;     ///< percent
  Interval bootstrap;  ///< percent; subject-cluster percentile interval (the cells' resamples)
};

/// Gain of a condition over the reference at one SNR.
struct GainRow {
  std::string condition, reference;
  double snr_db = 0.0;
  double gain_pp = 0.0;  ///< 100·(P_c − P_ref), percentage points
  std::optional<double>
      relative_gain;  ///< Sumby & Pollack (1954): (P_c − P_ref)/(1 − P_ref); none when P_ref = 1
  std::optional<double>
      share_of_real_video;  ///< (P_TH − P_A)/(P_AV − P_A); none for the real video or P_AV = P_A
  double rau_gain = 0.0;    ///< RAU_c − RAU_ref of the pooled counts
  /// Percentage points; subject-cluster percentile interval of the gain (the same resampled subjects for
  /// both cells, the cells' seed); NaN when no resample has trials in both cells.
  Interval bootstrap{std::nan(""), std::nan("")};
};

struct TableOptions {
  int bootstrap_resamples = 2000;
  uint64_t seed = 1;
  double level = 0.95;
  std::string real_video =
      "AV";           ///< the condition whose gain the talking heads' gains are a share of ("": none)
  bool gains = true;  ///< gains over the design's first condition (false: it is not the reference)
};

struct Tables {
  std::vector<PercentCorrectRow> percent_correct;  ///< condition-major (design order), SNR ascending
  std::vector<SubjectRow> per_subject;
  std::vector<ItemRow> per_item;
  std::vector<GainRow> gains;
  std::vector<std::string> notes;  ///< what could not be computed and why
};

Tables computeTables(const Design& design, const TableOptions& options);

/// Subject-cluster bootstrap: resamples subjects with replacement and returns,
/// per cell, the sorted resampled percents (cells without trials in a resample are skipped).
std::vector<std::vector<double>> bootstrapCellPercents(const Design& design, int resamples, uint64_t seed);

/// The same for any per-subject counts: counts[subject][unit] → per unit the sorted resampled percents.
/// Resample b draws the same subjects for the same seed whatever the units.
std::vector<std::vector<double>> bootstrapPercents(const std::vector<std::vector<Count>>& counts,
                                                   int resamples, uint64_t seed);

}  // namespace fala::analysis
