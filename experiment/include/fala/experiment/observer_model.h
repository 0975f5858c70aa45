// Simulated subjects: a documented model of how a listener answers one trial
// (docs/simulated-subjects.md). They go through the same schedule and store
// code as the real window, and serve pipeline tests, the demo and power
// analysis.
//
// Per trial (stimulus s, subject j, item i, condition c, SNR x in dB):
//   p_audio  = 1 / (1 + exp(−(x − T − u_j − w_i) / σ))   the audio alone identifies the item
//   p_visual = logistic(logit(v_c) + z_j)                   the face alone identifies it
//   P(identified) = 1 − (1 − p_audio)(1 − p_visual)        independent channels (probability summation)
// If not identified, the subject answers "none" with probability q_none, else
// guesses: with probability q_class an item of the same viseme class (other
// than … any in it), otherwise any item; a guess can be right by chance.
// A lapse rate λ replaces the answer by a uniformly random option.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fala/experiment/stimulus.h"

namespace fala::experiment {

struct ObserverParams {
  double threshold_db = -15.0;  ///< T: audio-only 50 % identification point
  double spread_db = 3.5;       ///< σ: logistic scale of the audio channel
  double subjectSd_db = 1.5;    ///< SD of u_j
  double itemSd_db = 1.5;       ///< SD of w_i
  /// v_c: probability that the face alone identifies the item, per condition
  /// kind; conditions not listed get 0 (audio alone).
  std::map<std::string, double> visual = {{"video", 0.50}, {"talking-head", 0.13}};
  double visualSubjectSd = 0.5;  ///< SD of z_j on the logit scale
  double noneRate = 0.25;        ///< q_none
  double classConfusion = 0.6;   ///< q_class
  double lapse = 0.01;           ///< λ
};

struct ItemInfo {
  std::string id;
  std::string visemeClass;  ///< e.g. the homophene group of its consonant
};

class SimulatedObserver {
 public:
  /// `conditionKinds` maps condition ids to kinds ("audio-only", "video",
  /// "talking-head", or a model name for talking heads such as "talking-head").
  SimulatedObserver(ObserverParams params, std::vector<ItemInfo> items,
                    std::map<std::string, std::string> conditionKinds, uint64_t seed);

  /// The answer to one stimulus: an item id or "none". Deterministic given
  /// the observer's seed and `trialKey` (e.g. the trial index), so a resumed
  /// session answers its remaining trials exactly as an unbroken one would.
  std::string answer(const Stimulus& s, uint64_t trialKey);

  /// The model's probability that the answer is correct (for tests and power analysis).
  double pCorrect(const Stimulus& s) const;

 private:
  double pIdentified(const Stimulus& s) const;
  ObserverParams params_;
  std::vector<ItemInfo> items_;
  std::map<std::string, std::string> kinds_;
  std::map<std::string, double> itemOffset_;
  double subjectOffset_ = 0;
  double visualOffset_ = 0;
  uint64_t answerSeed_ = 0;
};

}  // namespace fala::experiment
