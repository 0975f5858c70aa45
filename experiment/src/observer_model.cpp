#include "fala/experiment/observer_model.h"

#include <cmath>
#include <numbers>

#include "fala/core/error.h"

#include "random.h"

namespace fala::experiment {
namespace {

double logistic(double z) {
  return 1.0 / (1.0 + std::exp(-z));
}
double logit(double p) {
  return std::log(p / (1.0 - p));
}

// Standard normal from two uniforms (Box–Muller), portable.
double normal(detail::SplitMix64& rng) {
  const double u1 = (static_cast<double>(rng.next() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng.next() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// Item offsets are a property of the items, the same for every subject:
// seeded by the item id alone.
double itemOffset(const std::string& id, double sd) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : id) h = (h ^ c) * 0x100000001b3ull;
  detail::SplitMix64 rng(h);
  return sd * normal(rng);
}

}  // namespace

SimulatedObserver::SimulatedObserver(ObserverParams params, std::vector<ItemInfo> items,
                                     std::map<std::string, std::string> conditionKinds, uint64_t seed)
    : params_(std::move(params)), items_(std::move(items)), kinds_(std::move(conditionKinds)) {
  if (items_.empty()) throw Error("simulated observer: no items");
  detail::SplitMix64 rng(seed);
  subjectOffset_ = params_.subjectSd_db * normal(rng);
  visualOffset_ = params_.visualSubjectSd * normal(rng);
  answerSeed_ = rng.next();
  for (const ItemInfo& i : items_) itemOffset_[i.id] = itemOffset(i.id, params_.itemSd_db);
}

double SimulatedObserver::pIdentified(const Stimulus& s) const {
  const auto off = itemOffset_.find(s.item);
  const double w = off == itemOffset_.end() ? 0.0 : off->second;
  const double pa = logistic((s.snr_db - params_.threshold_db - subjectOffset_ - w) / params_.spread_db);
  double pv = 0;
  if (const auto k = kinds_.find(s.condition); k != kinds_.end()) {
    if (const auto v = params_.visual.find(k->second); v != params_.visual.end() && v->second > 0)
      pv = logistic(logit(std::min(v->second, 1.0 - 1e-9)) + visualOffset_);
  }
  return 1.0 - (1.0 - pa) * (1.0 - pv);
}

double SimulatedObserver::pCorrect(const Stimulus& s) const {
  const double n = static_cast<double>(items_.size());
  std::string cls;
  for (const ItemInfo& i : items_)
    if (i.id == s.item) cls = i.visemeClass;
  double inClass = 0;
  for (const ItemInfo& i : items_) inClass += i.visemeClass == cls;
  const double guessRight =
      params_.classConfusion / std::max(inClass, 1.0) + (1 - params_.classConfusion) / n;
  const double p = pIdentified(s);
  const double answered = p + (1 - p) * (1 - params_.noneRate) * guessRight;
  return (1 - params_.lapse) * answered + params_.lapse / (n + 1);
}

std::string SimulatedObserver::answer(const Stimulus& s, uint64_t trialKey) {
  detail::SplitMix64 rng(answerSeed_ ^ (trialKey * 0xD1B54A32D192ED03ull));
  auto uniform = [&rng] { return static_cast<double>(rng.next() >> 11) * 0x1.0p-53; };
  const size_t n = items_.size();
  if (uniform() < params_.lapse) {
    const size_t k = static_cast<size_t>(uniform() * static_cast<double>(n + 1));
    return k >= n ? "none" : items_[k].id;
  }
  if (uniform() < pIdentified(s)) return s.item;
  if (uniform() < params_.noneRate) return "none";
  std::string cls;
  for (const ItemInfo& i : items_)
    if (i.id == s.item) cls = i.visemeClass;
  std::vector<const ItemInfo*> pool;
  if (uniform() < params_.classConfusion)
    for (const ItemInfo& i : items_)
      if (i.visemeClass == cls) pool.push_back(&i);
  if (pool.empty())
    for (const ItemInfo& i : items_) pool.push_back(&i);
  const size_t k =
      std::min(pool.size() - 1, static_cast<size_t>(uniform() * static_cast<double>(pool.size())));
  return pool[k]->id;
}

}  // namespace fala::experiment
