// Adaptive tracks; see adaptive.h and docs/adaptive.md.
#include "fala/experiment/adaptive.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fala/core/error.h"

#include "random.h"

namespace fala::experiment {

AdaptiveTrack::AdaptiveTrack(const stimuli::ProcedureSettings& p) : p_(&p) {
  top_ = std::llround((p.max_db - p.min_db) / p.grid_db);
  level_ = std::llround((p.start_db - p.min_db) / p.grid_db);
}

double AdaptiveTrack::snr_db() const {
  return p_->min_db + static_cast<double>(level_) * p_->grid_db;
}

bool AdaptiveTrack::done() const {
  return (p_->stopReversals > 0 && reversals() >= p_->stopReversals) ||
         (p_->maxTrials > 0 && trials_ >= p_->maxTrials);
}

TrackStep AdaptiveTrack::answer(bool correct) {
  TrackStep s;
  s.snr_db = snr_db();
  s.trackTrial = trials_++;
  int move = 0;  // +1 up, −1 down
  if (!correct) {
    correctRun_ = 0;
    move = +1;
  } else if (++correctRun_ >= p_->down) {  // weighted rules have down = 1
    correctRun_ = 0;
    move = -1;
  }
  if (move != 0) {
    if (direction_ != 0 && move != direction_) {
      s.reversal = true;
      reversalSnrs_db_.push_back(s.snr_db);
    }
    direction_ = move;
    const double step = move > 0 ? p_->upStep_db(reversals()) : p_->downStep_db(reversals());
    const int64_t units = std::llround(step / p_->grid_db);
    const int64_t before = level_;
    level_ = std::clamp<int64_t>(level_ + move * units, 0, top_);
    s.step_db = static_cast<double>(level_ - before) * p_->grid_db;
  }
  s.reversals = reversals();
  s.direction = direction_;
  return s;
}

std::optional<double> srtOfReversals(const std::vector<double>& r, int n) {
  if (n <= 0 || static_cast<int>(r.size()) < n) return std::nullopt;
  return std::accumulate(r.end() - n, r.end(), 0.0) / n;
}

std::optional<double> AdaptiveTrack::srt_db() const {
  return srtOfReversals(reversalSnrs_db_, p_->srtReversals);
}

AdaptivePlan::AdaptivePlan(const stimuli::ProcedureSettings& p, std::vector<std::string> conditions,
                           std::vector<std::string> items, uint64_t seed)
    : p_(&p), conditions_(std::move(conditions)), items_(std::move(items)), seed_(seed) {
  if (conditions_.empty() || items_.empty()) throw InternalError("AdaptivePlan: no conditions or no items");
  for (size_t t = 0; t < conditions_.size(); ++t) tracks_.emplace_back(p);
}

bool AdaptivePlan::done() const {
  return std::all_of(tracks_.begin(), tracks_.end(), [](const AdaptiveTrack& t) { return t.done(); });
}

std::optional<size_t> AdaptivePlan::trackOf(const std::string& condition) const {
  for (size_t t = 0; t < conditions_.size(); ++t)
    if (conditions_[t] == condition) return t;
  return std::nullopt;
}

namespace {

// A seeded permutation of 0 … n−1 (Fisher–Yates with SplitMix64::below).
std::vector<size_t> permutation(size_t n, uint64_t seed) {
  std::vector<size_t> out(n);
  std::iota(out.begin(), out.end(), size_t{0});
  detail::SplitMix64 rng(seed);
  for (size_t i = n; i > 1; --i) std::swap(out[i - 1], out[rng.below(i)]);
  return out;
}

uint64_t mix(uint64_t a, uint64_t b) {
  return detail::SplitMix64(a ^ (b * 0xD1B54A32D192ED03ull)).next();
}

}  // namespace

std::string AdaptivePlan::itemFor(size_t track, int trackTrial) const {
  const size_t n = items_.size();
  const auto cycle = static_cast<uint64_t>(trackTrial) / n;
  const auto order = [&](uint64_t c) { return permutation(n, mix(mix(seed_, track + 1), c + 1)); };
  std::vector<size_t> perm = order(cycle);
  // Never the same item twice in a row across the end of a cycle.
  if (cycle > 0 && n > 1 && perm.front() == order(cycle - 1).back()) std::swap(perm[0], perm[1]);
  return items_[perm[static_cast<size_t>(trackTrial) % n]];
}

AdaptivePlan::Next AdaptivePlan::next() const {
  std::vector<size_t> open;
  for (size_t t = 0; t < tracks_.size(); ++t)
    if (!tracks_[t].done()) open.push_back(t);
  if (open.empty()) throw InternalError("AdaptivePlan::next: every track has ended");
  detail::SplitMix64 rng(mix(seed_ ^ 0x747261636bull, static_cast<uint64_t>(answered_) + 1));
  Next n;
  n.track = open[rng.below(open.size())];
  n.condition = conditions_[n.track];
  n.trackTrial = tracks_[n.track].trials();
  n.item = itemFor(n.track, n.trackTrial);
  n.snr_db = tracks_[n.track].snr_db();
  return n;
}

TrackStep AdaptivePlan::answer(bool correct) {
  const Next n = next();
  ++answered_;
  return tracks_[n.track].answer(correct);
}

int AdaptivePlan::totalEstimate() const {
  if (p_->maxTrials > 0) return p_->maxTrials * static_cast<int>(tracks_.size());
  return answered_ + (done() ? 0 : 1);
}

}  // namespace fala::experiment
