// SRTs and benefits of adaptive procedures; see adaptive_srt.h.
#include "fala/analysis/adaptive_srt.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace fala::analysis {

bool hasAdaptiveTrials(const std::vector<Trial>& trials) {
  return std::any_of(trials.begin(), trials.end(), [](const Trial& t) { return t.adaptive.has_value(); });
}

std::optional<double> meanOfLastReversals(const std::vector<double>& r, int n) {
  if (n < 1 || static_cast<int>(r.size()) < n) return std::nullopt;
  return std::accumulate(r.end() - n, r.end(), 0.0) / n;
}

namespace {

std::vector<std::string> subjectsInOrder(const std::vector<Trial>& trials) {
  std::vector<std::string> out;
  for (const Trial& t : trials)
    if (std::find(out.begin(), out.end(), t.subject) == out.end()) out.push_back(t.subject);
  return out;
}

TrackResult track(const std::vector<Trial>& trials, const std::string& subject,
                  const std::string& condition) {
  TrackResult r;
  r.subject = subject;
  r.condition = condition;
  std::vector<double> reversals;
  for (const Trial& t : trials) {
    if (t.subject != subject || t.condition != condition || !t.adaptive) continue;
    r.points.push_back({t.adaptive->track_trial, t.snr_db, t.correct, t.adaptive->reversal});
    r.srt_reversals = t.adaptive->srt_reversals;
    r.rule = t.adaptive->rule;
    r.target_percent = t.adaptive->target_percent;
  }
  std::sort(r.points.begin(), r.points.end(),
            [](const TrackPoint& a, const TrackPoint& b) { return a.track_trial < b.track_trial; });
  for (const TrackPoint& p : r.points)
    if (p.reversal) reversals.push_back(p.snr_db);
  r.reversals = static_cast<int>(reversals.size());
  r.srt_db = meanOfLastReversals(reversals, r.srt_reversals);
  return r;
}

const TrackResult* find(const AdaptiveAnalysis& a, const std::string& subject, const std::string& condition) {
  for (const TrackResult& t : a.tracks)
    if (t.subject == subject && t.condition == condition) return &t;
  return nullptr;
}

}  // namespace

AdaptiveAnalysis analyseAdaptive(const std::vector<Trial>& trials, const std::vector<std::string>& conditions,
                                 const std::string& reference) {
  AdaptiveAnalysis a;
  const std::vector<std::string> subjects = subjectsInOrder(trials);
  for (const std::string& s : subjects)
    for (const std::string& c : conditions) {
      TrackResult t = track(trials, s, c);
      if (t.points.empty()) continue;
      if (!t.srt_db)
        a.notes.push_back("subject " + s + ", condition " + c + ": " + std::to_string(t.reversals) +
                          " reversal(s), fewer than the " + std::to_string(t.srt_reversals) +
                          " the SRT averages: no SRT (the track ended on its trial limit)");
      a.tracks.push_back(std::move(t));
    }
  for (const std::string& c : conditions) {
    std::vector<double> v;
    for (const TrackResult& t : a.tracks)
      if (t.condition == c && t.srt_db) v.push_back(*t.srt_db);
    ConditionSrt out{c, static_cast<int>(v.size()), NAN, NAN};
    if (!v.empty()) out.mean_db = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    if (v.size() > 1) {
      double ss = 0;
      for (double x : v) ss += (x - out.mean_db) * (x - out.mean_db);
      out.sd_db = std::sqrt(ss / static_cast<double>(v.size() - 1));
    }
    a.conditions.push_back(out);
  }
  if (reference.empty()) return a;
  for (const std::string& c : conditions) {
    if (c == reference) continue;
    SrtBenefit b;
    b.condition = c;
    b.reference = reference;
    for (const std::string& s : subjects) {
      const TrackResult *ref = find(a, s, reference), *cond = find(a, s, c);
      if (ref && cond && ref->srt_db && cond->srt_db) {
        b.subjects.push_back(s);
        b.benefit_db.push_back(*ref->srt_db - *cond->srt_db);
      } else if (ref || cond) {
        a.notes.push_back("benefit of " + c + ": subject " + s + " left out (no SRT in both conditions)");
      }
    }
    if (b.benefit_db.empty()) continue;
    b.mean_db = std::accumulate(b.benefit_db.begin(), b.benefit_db.end(), 0.0) /
                static_cast<double>(b.benefit_db.size());
    b.t = pairedTTest(b.benefit_db);
    b.wilcoxon = wilcoxonSignedRank(b.benefit_db);
    a.benefits.push_back(std::move(b));
  }
  return a;
}

}  // namespace fala::analysis
