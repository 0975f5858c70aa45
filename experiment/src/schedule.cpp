#include "fala/experiment/schedule.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "fala/core/error.h"

#include "random.h"

namespace fala::experiment {
namespace {

using detail::SplitMix64;

// Stimuli as category indices, so the search works on small integers.
struct Coded {
  std::vector<int> item, condition, snr;
  int items = 0, conditions = 0, snrs = 0;
};

template <typename Key>
int codeOf(std::map<Key, int>& codes, const Key& k) {
  return codes.emplace(k, static_cast<int>(codes.size())).first->second;
}

Coded encode(const std::vector<Stimulus>& stimuli) {
  // Codes in order of first appearance, so conditions keep the protocol's order.
  std::map<std::string, int> items, conditions;
  std::map<double, int> snrs;
  std::vector<std::string> condOrder;
  Coded c;
  for (const Stimulus& s : stimuli) {
    c.item.push_back(codeOf(items, s.item));
    c.condition.push_back(codeOf(conditions, s.condition));
    c.snr.push_back(codeOf(snrs, s.snr_db));
  }
  c.items = static_cast<int>(items.size());
  c.conditions = static_cast<int>(conditions.size());
  c.snrs = static_cast<int>(snrs.size());
  return c;
}

// Depth-first search over orders with random candidate order and pruning by
// necessary counting bounds; each block of positions draws from its own pool.
class Search {
 public:
  Search(const Coded& c, const ScheduleOptions& o, SplitMix64& rng) : c_(c), o_(o), rng_(rng) {}

  // Orders `pool` (stimulus indices) after the already placed `out`.
  bool run(std::vector<int> pool, std::vector<int>& out, bool capConditions) {
    capConditions_ = capConditions;
    pool_ = std::move(pool);
    used_.assign(pool_.size(), false);
    itemLeft_.assign(c_.items, 0);
    condLeft_.assign(c_.conditions, 0);
    snrLeft_.assign(c_.snrs, 0);
    for (int s : pool_) ++itemLeft_[c_.item[s]], ++condLeft_[c_.condition[s]], ++snrLeft_[c_.snr[s]];
    steps_ = 0;
    return dfs(out, pool_.size());
  }

 private:
  static constexpr long kMaxSteps = 2'000'000;

  int runLength(const std::vector<int>& out, const std::vector<int>& cat, int value) const {
    int r = 0;
    for (auto it = out.rbegin(); it != out.rend() && cat[*it] == value; ++it) ++r;
    return r;
  }

  bool allowed(const std::vector<int>& out, int s) const {
    if (out.empty()) return true;
    if (c_.item[out.back()] == c_.item[s]) return false;
    if (o_.maxRunSnr > 0 && runLength(out, c_.snr, c_.snr[s]) >= o_.maxRunSnr) return false;
    if (capConditions_ && o_.maxRunCondition > 0 &&
        runLength(out, c_.condition, c_.condition[s]) >= o_.maxRunCondition)
      return false;
    return true;
  }

  // Necessary conditions for the remaining `left` stimuli to be placeable
  // after `out`: no item needs more than every other slot, no capped category
  // more runs than the others can separate.
  bool feasible(const std::vector<int>& out, size_t left) const {
    const int last = out.empty() ? -1 : out.back();
    const long R = static_cast<long>(left);
    for (int i = 0; i < c_.items; ++i) {
      const long n = itemLeft_[i];
      const long bound = (last >= 0 && c_.item[last] == i) ? R / 2 : (R + 1) / 2;
      if (n > bound) return false;
    }
    auto capped = [&](const std::vector<int>& leftCount, const std::vector<int>& cat, int cap) {
      if (cap <= 0) return true;
      for (size_t v = 0; v < leftCount.size(); ++v) {
        const long n = leftCount[v];
        const long run = last >= 0 ? runLength(out, cat, static_cast<int>(v)) : 0;
        if (n > static_cast<long>(cap) * (R - n + 1) - run) return false;
      }
      return true;
    };
    return capped(snrLeft_, c_.snr, o_.maxRunSnr) &&
           (!capConditions_ || capped(condLeft_, c_.condition, o_.maxRunCondition));
  }

  void take(int k, int delta) {
    const int s = pool_[k];
    used_[k] = delta < 0;
    itemLeft_[c_.item[s]] += delta;
    condLeft_[c_.condition[s]] += delta;
    snrLeft_[c_.snr[s]] += delta;
  }

  bool dfs(std::vector<int>& out, size_t left) {
    if (left == 0) return true;
    if (++steps_ > kMaxSteps) return false;
    std::vector<int> candidates;
    for (size_t k = 0; k < pool_.size(); ++k)
      if (!used_[k] && allowed(out, pool_[k])) candidates.push_back(static_cast<int>(k));
    for (size_t i = candidates.size(); i > 1; --i) std::swap(candidates[i - 1], candidates[rng_.below(i)]);
    for (int k : candidates) {
      take(k, -1);
      out.push_back(pool_[k]);
      if (feasible(out, left - 1) && dfs(out, left - 1)) return true;
      out.pop_back();
      take(k, +1);
      if (steps_ > kMaxSteps) return false;
    }
    return false;
  }

  const Coded& c_;
  const ScheduleOptions& o_;
  SplitMix64& rng_;
  bool capConditions_ = true;
  std::vector<int> pool_;
  std::vector<bool> used_;
  std::vector<int> itemLeft_, condLeft_, snrLeft_;
  long steps_ = 0;
};

// An input error of the protocol: its stimuli and its [session.schedule]
// constraints contradict each other.
InputError infeasible(const ScheduleOptions& o) {
  return InputError(
      {"", 0, "session.schedule"},
      "the stimuli cannot be ordered under the schedule constraints (no item twice in a row, at most " +
          std::to_string(o.maxRunCondition) + " trials of one condition and " + std::to_string(o.maxRunSnr) +
          " of one SNR in a row): relax max_run_condition / max_run_snr in the protocol's "
          "[session.schedule]");
}

}  // namespace

std::vector<int> williamsRow(int n, int row) {
  // First row 0, 1, n−1, 2, n−2, …; row r adds r (mod n). For odd n the
  // mirrored rows r ≥ n complete the carry-over balance.
  std::vector<int> first;
  for (int j = 0, lo = 1, hi = n - 1; j < n; ++j) {
    if (j == 0)
      first.push_back(0);
    else if (j % 2 == 1)
      first.push_back(lo++);
    else
      first.push_back(hi--);
  }
  const int rows = n % 2 == 0 ? n : 2 * n;
  const int r = ((row % rows) + rows) % rows;
  std::vector<int> out(n);
  for (int j = 0; j < n; ++j) out[j] = (first[j] + r) % n;
  if (r >= n) std::reverse(out.begin(), out.end());
  return out;
}

uint64_t subjectSeed(uint64_t studySeed, const std::string& subjectCode) {
  // FNV-1a of the code, mixed with the study seed through SplitMix64.
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char ch : subjectCode) h = (h ^ ch) * 0x100000001b3ull;
  return SplitMix64(studySeed ^ h).next();
}

Schedule makeSchedule(const std::vector<Stimulus>& stimuli, const ScheduleOptions& options, uint64_t seed,
                      int subjectOrdinal) {
  Schedule schedule;
  schedule.seed = seed;
  if (stimuli.empty()) return schedule;
  const Coded coded = encode(stimuli);
  SplitMix64 rng(seed);
  Search search(coded, options, rng);
  std::vector<int> order;
  std::vector<int> blockOf;

  if (options.blockByCondition) {
    std::vector<std::string> conditionNames(coded.conditions);
    for (size_t s = 0; s < stimuli.size(); ++s) conditionNames[coded.condition[s]] = stimuli[s].condition;
    const std::vector<int> blocks =
        options.latinSquare ? williamsRow(coded.conditions, subjectOrdinal) : [&] {
          std::vector<int> v(coded.conditions);
          std::iota(v.begin(), v.end(), 0);
          return v;
        }();
    for (size_t b = 0; b < blocks.size(); ++b) {
      std::vector<int> pool;
      for (size_t s = 0; s < stimuli.size(); ++s)
        if (coded.condition[s] == blocks[b]) pool.push_back(static_cast<int>(s));
      if (!search.run(pool, order, /*capConditions=*/false)) throw infeasible(options);
      blockOf.resize(order.size(), static_cast<int>(b));
      schedule.blockOrder.push_back(conditionNames[blocks[b]]);
    }
  } else {
    std::vector<int> pool(stimuli.size());
    std::iota(pool.begin(), pool.end(), 0);
    if (!search.run(pool, order, /*capConditions=*/true)) throw infeasible(options);
    blockOf.assign(order.size(), 0);
  }

  for (size_t i = 0; i < order.size(); ++i)
    schedule.trials.push_back({static_cast<int>(i), blockOf[i], stimuli[static_cast<size_t>(order[i])]});
  return schedule;
}

std::string checkSchedule(const Schedule& schedule, const ScheduleOptions& o) {
  int condRun = 0, snrRun = 0;
  for (size_t i = 0; i < schedule.trials.size(); ++i) {
    const Stimulus& s = schedule.trials[i].stimulus;
    if (i > 0) {
      const Stimulus& p = schedule.trials[i - 1].stimulus;
      if (p.item == s.item) return "trial " + std::to_string(i) + ": item " + s.item + " twice in a row";
      condRun = p.condition == s.condition ? condRun + 1 : 1;
      snrRun = p.snr_db == s.snr_db ? snrRun + 1 : 1;
    } else {
      condRun = snrRun = 1;
    }
    if (!o.blockByCondition && o.maxRunCondition > 0 && condRun > o.maxRunCondition)
      return "trial " + std::to_string(i) + ": more than " + std::to_string(o.maxRunCondition) +
             " of condition " + s.condition + " in a row";
    if (o.maxRunSnr > 0 && snrRun > o.maxRunSnr)
      return "trial " + std::to_string(i) + ": more than " + std::to_string(o.maxRunSnr) +
             " of one SNR in a row";
    if (o.blockByCondition && i > 0 && schedule.trials[i].block == schedule.trials[i - 1].block &&
        schedule.trials[i - 1].stimulus.condition != s.condition)
      return "trial " + std::to_string(i) + ": two conditions in one block";
  }
  return {};
}

}  // namespace fala::experiment
