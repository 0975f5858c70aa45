#include "fala/analysis/design.h"

#include <algorithm>
#include <map>

#include "fala/core/error.h"
#include "fala/core/text.h"

namespace fala::analysis {

namespace {

template <typename T>
std::vector<T> sortedLevels(const std::vector<Trial>& trials, T Trial::*field) {
  std::vector<T> v;
  v.reserve(trials.size());
  for (const Trial& t : trials) v.push_back(t.*field);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

template <typename T>
int indexOf(const std::vector<T>& levels, const T& value) {
  return static_cast<int>(std::lower_bound(levels.begin(), levels.end(), value) - levels.begin());
}

}  // namespace

Design buildDesign(const TrialSet& set, const std::string& reference) {
  if (set.trials.empty())
    throw InputError({set.source},
                     "no trials: expected at least one row of subject,condition,snr_db,item,correct");
  Design d;
  d.subjects = sortedLevels(set.trials, &Trial::subject);
  d.items = sortedLevels(set.trials, &Trial::item);
  d.snrs_db = sortedLevels(set.trials, &Trial::snr_db);
  std::vector<std::string> conds = sortedLevels(set.trials, &Trial::condition);
  const std::string ref = reference.empty() ? conds.front() : reference;
  auto it = std::find(conds.begin(), conds.end(), ref);
  if (it == conds.end()) {
    std::string msg = "reference condition \"" + ref +
                      "\" is not in the data (conditions: " + text::join(conds, ", ") + ")";
    const auto close = text::closeMatches(ref, conds);
    if (!close.empty()) msg += "; did you mean \"" + close.front() + "\"?";
    throw InputError({set.source, 0, "condition"}, msg);
  }
  conds.erase(it);
  d.conditions.push_back(ref);
  d.conditions.insert(d.conditions.end(), conds.begin(), conds.end());
  std::map<std::string, int> condIndex;
  for (size_t i = 0; i < d.conditions.size(); ++i) condIndex[d.conditions[i]] = static_cast<int>(i);
  const size_t n = set.trials.size();
  d.subject.resize(n), d.condition.resize(n), d.snr.resize(n), d.item.resize(n), d.correct.resize(n);
  d.response.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Trial& t = set.trials[i];
    d.subject[i] = indexOf(d.subjects, t.subject);
    d.condition[i] = condIndex[t.condition];
    d.snr[i] = indexOf(d.snrs_db, t.snr_db);
    d.item[i] = indexOf(d.items, t.item);
    d.correct[i] = t.correct ? 1 : 0;
    d.response[i] = t.response;
  }
  return d;
}

std::vector<std::vector<Count>> Design::subjectCellCounts() const {
  std::vector<std::vector<Count>> counts(subjects.size(), std::vector<Count>(static_cast<size_t>(cells())));
  for (size_t i = 0; i < trials(); ++i) {
    Count& c = counts[static_cast<size_t>(subject[i])][static_cast<size_t>(cellIndex(condition[i], snr[i]))];
    c.correct += correct[i];
    c.n += 1;
  }
  return counts;
}

std::vector<Count> Design::cellCounts() const {
  std::vector<Count> counts(static_cast<size_t>(cells()));
  for (size_t i = 0; i < trials(); ++i) {
    Count& c = counts[static_cast<size_t>(cellIndex(condition[i], snr[i]))];
    c.correct += correct[i];
    c.n += 1;
  }
  return counts;
}

}  // namespace fala::analysis
