#include "fala/experiment/session.h"

#include <algorithm>
#include <cmath>

#include "fala/core/error.h"
#include "fala/stimuli/noise.h"

namespace fala::experiment {

const Stimulus* StudySpec::cleanStimulus(const std::string& item, const std::string& condition) const {
  for (const Stimulus& s : stimuli)
    if (s.item == item && s.condition == condition) return &s;
  return nullptr;
}

Session::Session(Store& store, const StudySpec& spec, const std::string& subjectCode, const std::string& mode)
    : store_(store), spec_(spec) {
  store_.bindStudy(spec_.info);
  subjectId_ = store_.subject(subjectCode);
  if (spec_.procedure.adaptive()) {
    startAdaptive(subjectCode, mode);
    return;
  }
  // A subject who has answered everything gets no session row: a rerun must
  // not add an empty "completed" session per finished subject.
  if (store_.hasSchedule(subjectId_)) {
    schedule_ = store_.loadSchedule(subjectId_);
    refresh();
    if (done()) {
      closed_ = true;
      return;
    }
  }
  // The session row (the subject's lock: refused while another live process
  // runs this subject) comes before the schedule, so two processes starting a
  // new subject at once cannot both make one.
  sessionId_ = store_.beginSession(subjectId_, mode);
  if (!store_.hasSchedule(subjectId_)) {
    const Schedule fresh = makeSchedule(spec_.stimuli, spec_.schedule, subjectSeed(spec_.seed, subjectCode),
                                        store_.subjectOrdinal(subjectId_));
    store_.saveSchedule(subjectId_, fresh);
  }
  schedule_ = store_.loadSchedule(subjectId_);
  refresh();
  if (position_ > 0 && !done())
    store_.logEvent(sessionId_, "resume", "resumed at trial " + std::to_string(position_));
}

void Session::startAdaptive(const std::string& subjectCode, const std::string& mode) {
  // The schedules row holds the subject's seed (no schedule_trials: the
  // trials follow the answers); the tracks are replayed from the answers.
  adaptiveSeed_ = subjectSeed(spec_.seed, subjectCode);
  if (store_.hasSchedule(subjectId_)) {
    adaptiveSeed_ = store_.loadSchedule(subjectId_).seed;
    replayAdaptive();
    if (done()) {
      closed_ = true;
      return;
    }
  }
  sessionId_ = store_.beginSession(subjectId_, mode);
  if (!store_.hasSchedule(subjectId_)) {
    Schedule fresh;
    fresh.seed = adaptiveSeed_;
    store_.saveSchedule(subjectId_, fresh);
  }
  replayAdaptive();
  if (position_ > 0 && !done())
    store_.logEvent(sessionId_, "resume", "resumed at trial " + std::to_string(position_));
}

void Session::replayAdaptive() {
  std::vector<std::string> items = spec_.itemIds;
  plan_ = std::make_unique<AdaptivePlan>(spec_.procedure, spec_.conditionIds, items, adaptiveSeed_);
  const std::vector<AdaptiveHistoryRow> history = store_.adaptiveHistory(subjectId_);
  for (const AdaptiveHistoryRow& h : history) {
    // Each stored answer must be the trial the tracks give at its place:
    // anything else is a database of another protocol or an edited one.
    const AdaptivePlan::Next n = plan_->done() ? AdaptivePlan::Next{} : plan_->next();
    if (plan_->done() || h.trial != plan_->answered() || n.condition != h.condition || n.item != h.item ||
        std::abs(n.snr_db - h.snr_db) > 1e-9 || n.trackTrial != h.record.trackTrial)
      throw InputError(
          {"", 0, "adaptive_trials"},
          "the stored answer to trial " + std::to_string(h.trial) +
              " does not follow the protocol's adaptive tracks (expected " +
              (plan_->done() ? std::string("none: the tracks had ended")
                             : n.condition + "/" + n.item + " at " + std::to_string(n.snr_db) + " dB") +
              "); the database belongs to another procedure");
    plan_->answer(h.correct);
  }
  position_ = plan_->answered();
  if (!plan_->done()) {
    const AdaptivePlan::Next n = plan_->next();
    const Stimulus* clean = spec_.cleanStimulus(n.item, n.condition);
    if (!clean)
      throw InputError({"", 0, "manifest.json"},
                       "the set has no clean clip of item " + n.item + " in condition " + n.condition);
    adaptiveCurrent_ = {position_, 0, *clean};
    adaptiveCurrent_.stimulus.snr_db = n.snr_db;
    adaptiveCurrent_.stimulus.runtimeMix = true;
  }
}

bool Session::done() const {
  if (plan_) return plan_->done();
  return position_ >= static_cast<int>(schedule_.trials.size()) && !repeat_;
}

int Session::total() const {
  if (plan_) return plan_->totalEstimate();
  return static_cast<int>(schedule_.trials.size());
}

void Session::refresh() {
  position_ = store_.firstUnanswered(subjectId_);
  repeat_.reset();
  if (!spec_.representFaulty) return;
  if (blockEnd_.empty())
    for (const ScheduledTrial& t : schedule_.trials)
      blockEnd_[t.block] = std::max(blockEnd_[t.block], t.index + 1);
  // The block's trials are contiguous in the schedule: a block is finished
  // when the first unanswered trial lies past its end. Fewest re-presentations
  // first, then schedule order.
  for (const FaultyAnswer& f : store_.faultyAnswers(subjectId_)) {
    if (f.trial < 0 || f.trial >= static_cast<int>(schedule_.trials.size())) continue;
    if (f.representations >= spec_.representLimit) continue;
    if (position_ < blockEnd_[schedule_.trials[static_cast<size_t>(f.trial)].block]) continue;
    if (!repeat_ || f.representations < repeat_->representations) repeat_ = f;
  }
}

const ScheduledTrial& Session::current() const {
  if (done()) throw InternalError("Session::current: the session has no current trial (all answered)");
  if (plan_) return adaptiveCurrent_;
  return schedule_.trials[static_cast<size_t>(repeat_ ? repeat_->trial : position_)];
}

bool Session::breakDue() const {
  return spec_.breakEvery > 0 && position_ > 0 && !done() && position_ % spec_.breakEvery == 0;
}

void Session::answer(Response r) {
  const ScheduledTrial& t = current();
  r.subjectId = subjectId_;
  r.sessionId = sessionId_;
  r.trial = t.index;
  r.stimulus = t.stimulus;
  r.correct = r.answer == t.stimulus.item;
  if (r.answeredUtc.empty()) r.answeredUtc = utcNow();
  if (plan_) {
    // The step is worked out on a copy: the tracks move only once the answer is stored.
    AdaptivePlan next = *plan_;
    const std::string track = next.next().condition;
    const TrackStep step = next.answer(r.correct);
    const stimuli::ProcedureSettings& p = spec_.procedure;
    const auto gridIndex = static_cast<uint64_t>(std::llround((t.stimulus.snr_db - p.min_db) / p.grid_db));
    uint64_t itemIndex = 0;
    while (itemIndex < spec_.itemIds.size() && spec_.itemIds[itemIndex] != t.stimulus.item) ++itemIndex;
    r.adaptive = AdaptiveRecord{track,
                                step.trackTrial,
                                step.step_db,
                                step.reversals,
                                step.direction,
                                step.reversal,
                                stimuli::noiseSeed(spec_.seed, itemIndex, gridIndex),
                                p.srtReversals,
                                p.ruleName,
                                p.targetPercent};
    store_.recordResponse(r);
    replayAdaptive();
    return;
  }
  r.supersedes = repeat_ ? repeat_->responseId : 0;
  store_.recordResponse(r);
  refresh();
}

bool Session::undo() {
  if (!spec_.allowUndo) return false;
  const int trial = store_.undoLast(subjectId_, sessionId_);
  if (trial < 0) return false;
  if (plan_) {
    replayAdaptive();
    return true;
  }
  refresh();
  return true;
}

void Session::log(const std::string& kind, const std::string& detail) {
  store_.logEvent(sessionId_, kind, detail);
}

void Session::close() {
  if (closed_) return;
  store_.endSession(sessionId_, done() ? "completed" : "aborted");
  closed_ = true;
}

}  // namespace fala::experiment
