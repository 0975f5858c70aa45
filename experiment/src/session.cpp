#include "fala/experiment/session.h"

#include <algorithm>

#include "fala/core/error.h"

namespace fala::experiment {

Session::Session(Store& store, const StudySpec& spec, const std::string& subjectCode, const std::string& mode)
    : store_(store), spec_(spec) {
  store_.bindStudy(spec_.info);
  subjectId_ = store_.subject(subjectCode);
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
  r.supersedes = repeat_ ? repeat_->responseId : 0;
  store_.recordResponse(r);
  refresh();
}

bool Session::undo() {
  if (!spec_.allowUndo) return false;
  const int trial = store_.undoLast(subjectId_, sessionId_);
  if (trial < 0) return false;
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
