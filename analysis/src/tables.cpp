#include "fala/analysis/tables.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <boost/math/distributions/normal.hpp>

#include "fala/analysis/random.h"

namespace fala::analysis {

Interval wilsonInterval(int x, int n, double level) {
  // Wilson (1927); the same expression as R's prop.test without continuity correction.
  const double z = boost::math::quantile(boost::math::normal(), 0.5 + level / 2.0);
  const double p = static_cast<double>(x) / n;
  const double z22n = z * z / (2.0 * n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z22n / (2.0 * n));
  Interval ci;
  ci.lo = p <= 0.0 ? 0.0 : (p + z22n - half) / (1.0 + 2.0 * z22n);
  ci.hi = p >= 1.0 ? 1.0 : (p + z22n + half) / (1.0 + 2.0 * z22n);
  return ci;
}

double rau(int x, int n) {
  // Studebaker (1985), eq. 1–2: the Freeman–Tukey arcsine on counts, linearly
  // rescaled so that RAU ≈ percent in the middle of the range.
  const double theta =
      std::asin(std::sqrt(static_cast<double>(x) / (n + 1.0))) + std::asin(std::sqrt((x + 1.0) / (n + 1.0)));
  return 146.0 / std::numbers::pi * theta - 23.0;
}

double quantileType7(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

std::vector<std::vector<double>> bootstrapPercents(const std::vector<std::vector<Count>>& counts,
                                                   int resamples, uint64_t seed) {
  const size_t subjects = counts.size();
  const size_t units = subjects ? counts.front().size() : 0;
  std::vector<std::vector<double>> out(units);
  if (subjects == 0) return out;
  for (auto& v : out) v.reserve(static_cast<size_t>(std::max(resamples, 0)));
  SplitMix64 rng(seed);
  std::vector<Count> sum(units);
  for (int b = 0; b < resamples; ++b) {
    std::fill(sum.begin(), sum.end(), Count{});
    for (size_t k = 0; k < subjects; ++k) {
      const auto& row = counts[rng.below(subjects)];
      for (size_t c = 0; c < units; ++c) sum[c].correct += row[c].correct, sum[c].n += row[c].n;
    }
    for (size_t c = 0; c < units; ++c)
      if (sum[c].n > 0) out[c].push_back(100.0 * sum[c].correct / sum[c].n);
  }
  for (auto& v : out) std::sort(v.begin(), v.end());
  return out;
}

std::vector<std::vector<double>> bootstrapCellPercents(const Design& d, int resamples, uint64_t seed) {
  return bootstrapPercents(d.subjectCellCounts(), resamples, seed);
}

namespace {

// Per resample b (the draws of bootstrapPercents for the same seed), the percent of every unit;
// NaN where the resample has no trials in the unit.
std::vector<std::vector<double>> resampledPercents(const std::vector<std::vector<Count>>& counts,
                                                   int resamples, uint64_t seed) {
  const size_t subjects = counts.size();
  const size_t units = subjects ? counts.front().size() : 0;
  std::vector<std::vector<double>> out;
  if (subjects == 0) return out;
  SplitMix64 rng(seed);
  std::vector<Count> sum(units);
  for (int b = 0; b < resamples; ++b) {
    std::fill(sum.begin(), sum.end(), Count{});
    for (size_t k = 0; k < subjects; ++k) {
      const auto& row = counts[rng.below(subjects)];
      for (size_t c = 0; c < units; ++c) sum[c].correct += row[c].correct, sum[c].n += row[c].n;
    }
    std::vector<double>& p = out.emplace_back(units, std::nan(""));
    for (size_t c = 0; c < units; ++c)
      if (sum[c].n > 0) p[c] = 100.0 * sum[c].correct / sum[c].n;
  }
  return out;
}

void addGains(const Design& d, const std::vector<PercentCorrectRow>& pc, const TableOptions& o, Tables& t) {
  const auto resampled = resampledPercents(d.subjectCellCounts(), o.bootstrap_resamples, o.seed);
  const double tail = (1.0 - o.level) / 2.0;
  const size_t nsnr = d.snrs_db.size();
  auto row = [&](size_t cond, size_t s) -> const PercentCorrectRow& { return pc[cond * nsnr + s]; };
  const auto video = std::find(d.conditions.begin(), d.conditions.end(), o.real_video);
  const bool haveVideo = video != d.conditions.end() && video != d.conditions.begin();
  if (!haveVideo && d.conditions.size() > 1)
    t.notes.push_back(o.real_video.empty()
                          ? "share_of_real_video not computed: the protocol has no video condition"
                          : "share_of_real_video not computed: the real-video condition \"" + o.real_video +
                                "\" is not a non-reference condition of the data");
  const size_t vi = haveVideo ? static_cast<size_t>(video - d.conditions.begin()) : 0;
  for (size_t c = 1; c < d.conditions.size(); ++c)
    for (size_t s = 0; s < nsnr; ++s) {
      const PercentCorrectRow& a = row(0, s);
      const PercentCorrectRow& x = row(c, s);
      if (a.count.n == 0 || x.count.n == 0) continue;
      GainRow g;
      g.condition = d.conditions[c];
      g.reference = d.conditions[0];
      g.snr_db = d.snrs_db[s];
      const double pa = a.count.proportion(), px = x.count.proportion();
      g.gain_pp = 100.0 * (px - pa);
      if (pa < 1.0) g.relative_gain = (px - pa) / (1.0 - pa);  // Sumby & Pollack (1954)
      g.rau_gain = x.rau - a.rau;
      std::vector<double> boot;
      for (const auto& p : resampled)
        if (std::isfinite(p[c * nsnr + s]) && std::isfinite(p[s])) boot.push_back(p[c * nsnr + s] - p[s]);
      std::sort(boot.begin(), boot.end());
      if (!boot.empty()) g.bootstrap = {quantileType7(boot, tail), quantileType7(boot, 1.0 - tail)};
      if (haveVideo && c != vi && row(vi, s).count.n > 0) {
        const double pv = row(vi, s).count.proportion();
        if (pv != pa) g.share_of_real_video = (px - pa) / (pv - pa);
      }
      t.gains.push_back(g);
    }
}

}  // namespace

Tables computeTables(const Design& d, const TableOptions& o) {
  Tables t;
  const auto cells = d.cellCounts();
  const auto perSubject = d.subjectCellCounts();
  const auto boot = bootstrapCellPercents(d, o.bootstrap_resamples, o.seed);
  const double tail = (1.0 - o.level) / 2.0;
  const size_t nsnr = d.snrs_db.size();
  for (size_t c = 0; c < d.conditions.size(); ++c)
    for (size_t s = 0; s < nsnr; ++s) {
      const size_t k = c * nsnr + s;
      PercentCorrectRow r;
      r.condition = d.conditions[c];
      r.snr_db = d.snrs_db[s];
      r.count = cells[k];
      for (const auto& subj : perSubject) r.subjects += subj[k].n > 0 ? 1 : 0;
      if (r.count.n > 0) {
        r.percent = 100.0 * r.count.proportion();
        const Interval w = wilsonInterval(r.count.correct, r.count.n, o.level);
        r.wilson = {100.0 * w.lo, 100.0 * w.hi};
        r.bootstrap = {quantileType7(boot[k], tail), quantileType7(boot[k], 1.0 - tail)};
        r.rau = rau(r.count.correct, r.count.n);
      } else {
        t.notes.push_back("no trials for condition " + r.condition + " at " + std::to_string(r.snr_db) +
                          " dB");
        r.percent = r.rau = std::nan("");
        r.wilson = r.bootstrap = {std::nan(""), std::nan("")};
      }
      t.percent_correct.push_back(r);
    }
  auto wilsonPercent = [&](const Count& n) {
    const Interval w = wilsonInterval(n.correct, n.n, o.level);
    return Interval{100.0 * w.lo, 100.0 * w.hi};
  };
  for (size_t subj = 0; subj < perSubject.size(); ++subj)
    for (size_t c = 0; c < d.conditions.size(); ++c)
      for (size_t s = 0; s < nsnr; ++s) {
        const Count n = perSubject[subj][c * nsnr + s];
        if (n.n == 0) continue;
        t.per_subject.push_back({d.subjects[subj], d.conditions[c], d.snrs_db[s], n, 100.0 * n.proportion(),
                                 rau(n.correct, n.n), wilsonPercent(n)});
      }
  // counts[subject][item × cell], resampled with the cells' seed: the same subjects in resample b.
  const size_t units = d.items.size() * static_cast<size_t>(d.cells());
  std::vector<std::vector<Count>> itemCounts(d.subjects.size(), std::vector<Count>(units));
  for (size_t i = 0; i < d.trials(); ++i) {
    Count& n = itemCounts[static_cast<size_t>(d.subject[i])]
                         [static_cast<size_t>(d.item[i]) * d.cells() + d.cellIndex(d.condition[i], d.snr[i])];
    n.correct += d.correct[i], n.n += 1;
  }
  const auto itemBoot = bootstrapPercents(itemCounts, o.bootstrap_resamples, o.seed);
  for (size_t it = 0; it < d.items.size(); ++it)
    for (size_t c = 0; c < d.conditions.size(); ++c)
      for (size_t s = 0; s < nsnr; ++s) {
        const size_t k = it * d.cells() + c * nsnr + s;
        Count n;
        for (const auto& subj : itemCounts) n.correct += subj[k].correct, n.n += subj[k].n;
        if (n.n == 0) continue;
        t.per_item.push_back({d.items[it],
                              d.conditions[c],
                              d.snrs_db[s],
                              n,
                              100.0 * n.proportion(),
                              rau(n.correct, n.n),
                              wilsonPercent(n),
                              {quantileType7(itemBoot[k], tail), quantileType7(itemBoot[k], 1.0 - tail)}});
      }
  if (o.gains) addGains(d, t.percent_correct, o, t);
  return t;
}

}  // namespace fala::analysis
