#include "fala/experiment/trial_flow.h"

#include <chrono>

#include <nlohmann/json.hpp>

#include "fala/core/error.h"

namespace fala::experiment {

namespace {
// What a loaded clip is: its file, and for a run-time mix also its SNR (one
// clean clip of an adaptive set is heard at many SNRs).
std::string loadKey(const Stimulus& s) {
  return s.runtimeMix ? s.file + "@" + std::to_string(s.snr_db) : s.file;
}
}  // namespace

const char* screenName(Screen s) {
  switch (s) {
    case Screen::Instructions:
      return "instructions";
    case Screen::Playing:
      return "playing";
    case Screen::Answering:
      return "answering";
    case Screen::InterTrial:
      return "inter-trial";
    case Screen::PracticeDone:
      return "practice-done";
    case Screen::Break:
      return "break";
    case Screen::Paused:
      return "paused";
    case Screen::ConfirmAbort:
      return "confirm-abort";
    case Screen::End:
      return "end";
    case Screen::Aborted:
      return "aborted";
  }
  return "?";
}

std::vector<Stimulus> practiceStimuli(const StudySpec& spec, const std::string& firstCondition) {
  std::vector<Stimulus> out;
  for (const std::string& item : spec.practiceItems) {
    const Stimulus* best = nullptr;
    for (const Stimulus& s : spec.stimuli)
      if (s.item == item && s.condition == firstCondition && (!best || s.snr_db > best->snr_db)) best = &s;
    if (best) out.push_back(*best);
  }
  return out;
}

TrialFlow::TrialFlow(Session& session, const StudySpec& spec, std::vector<Stimulus> practice,
                     ClipPlayer& player, std::function<double()> now_ms)
    : session_(session), spec_(spec), player_(player), now_(std::move(now_ms)) {
  // Practice is for a subject who has not begun the test; a resumed subject
  // goes straight back to the first unanswered trial.
  if (session_.position() == 0 && !session_.done()) practice_ = std::move(practice);
  inPractice_ = !practice_.empty();
  // A break that falls on the resume position was already taken (or its
  // moment passed with the crash): do not open the session with a break.
  breakShownAt_ = session_.position();
}

FlowProgress TrialFlow::progress() const {
  if (inPractice_) return {true, practiceIndex_, static_cast<int>(practice_.size())};
  return {false, session_.position(), session_.total()};
}

void TrialFlow::enter(Screen s) {
  screen_ = s;
}

const Stimulus* TrialFlow::nextStimulus() const {
  if (inPractice_) return practicePhase() ? &practice_[static_cast<size_t>(practiceIndex_)] : nullptr;
  return session_.done() ? nullptr : &session_.current().stimulus;
}

void TrialFlow::startTrial() {
  const Stimulus* s = nextStimulus();
  if (!s) throw InternalError("TrialFlow: no trial to start");
  current_ = *s;
  replays_ = 0;
  answerPause_ms_ = 0;
  practiceRight_.reset();
  if (check_)
    if (const std::string problem = check_(current_); !problem.empty()) return refuse(problem);
  if (loadedFile_ != loadKey(current_)) {
    player_.load(current_);
    loadedFile_ = loadKey(current_);
  }
  playClip();
}

void TrialFlow::refuse(const std::string& problem) {
  refusal_ = problem;
  refusedFile_ = current_.file;
  session_.log("stimulus-refused", problem + "; the session stops (every answer kept)");
  session_.close();
  enter(Screen::Aborted);
  finished_ = true;
}

void TrialFlow::playClip() {
  player_.play();
  playStart_ms_ = now_();
  playStartUtc_ = utcNow();
  enter(Screen::Playing);
}

void TrialFlow::tick() {
  if (screen_ == Screen::Playing && !player_.playing()) {
    playEnd_ms_ = now_();
    playEndUtc_ = utcNow();
    enter(Screen::Answering);
  } else if (screen_ == Screen::InterTrial && now_() - itiStart_ms_ >= spec_.interTrialInterval_s * 1000.0) {
    nextTrial();
  }
}

void TrialFlow::nextTrial() {
  if (inPractice_) {
    if (practicePhase())
      startTrial();
    else
      enter(Screen::PracticeDone);
    return;
  }
  if (session_.done()) return finishTest();
  if (session_.breakDue() && breakShownAt_ != session_.position()) {
    breakShownAt_ = session_.position();
    session_.log("break", "before trial " + std::to_string(session_.position()));
    enter(Screen::Break);
    return;
  }
  startTrial();
}

void TrialFlow::finishTest() {
  session_.close();
  enter(Screen::End);
}

void TrialFlow::proceed() {
  switch (screen_) {
    case Screen::Instructions:
      if (inPractice_) {
        session_.log("practice-start", std::to_string(practice_.size()) + " practice trial(s)");
        startTrial();
      } else {
        nextTrial();
      }
      break;
    case Screen::PracticeDone:
      session_.log("practice-end", "");
      inPractice_ = false;
      nextTrial();
      break;
    case Screen::Break:
      session_.log("break-end", "");
      startTrial();
      break;
    case Screen::End:
      finished_ = true;
      break;
    default:
      break;
  }
}

bool TrialFlow::answer(const std::string& item) {
  if (screen_ != Screen::Answering) return false;
  const double now = now_();
  const double fromEnd = now - playEnd_ms_ - answerPause_ms_;
  const double fromStart = now - playStart_ms_ - answerPause_ms_;
  const PlaybackReport rep = player_.report();
  if (inPractice_) {
    // Practice is never scored: the answer is kept as an event only.
    const nlohmann::json detail = {
        {"stimulus", current_.file},        {"item", current_.item}, {"answer", item},
        {"correct", item == current_.item}, {"rt_ms", fromEnd},      {"replays", replays_}};
    session_.log("practice-answer", detail.dump());
    practiceRight_ = item == current_.item;
    ++practiceIndex_;
  } else {
    Response r;
    r.answer = item;
    r.rtFromEnd_ms = fromEnd;
    r.rtFromStart_ms = fromStart;
    r.clipStartUtc = playStartUtc_;
    r.clipEndUtc = playEndUtc_;
    r.replays = replays_;
    r.avOffsetMean_ms = rep.avOffsetMean_ms;
    r.avOffsetMax_ms = rep.avOffsetMax_ms;
    r.lateFrames = rep.lateFrames;
    r.droppedFrames = rep.droppedFrames;
    r.frameLog = rep.frameLog;
    // Flagged when it happens, stored with the answer (docs/session-gui.md, "Honest trials").
    r.playbackFault = playbackFault(rep, spec_.playbackTolerance);
    lastFault_ = r.playbackFault;
    faulty_ += r.playbackFault.empty() ? 0 : 1;
    represented_ += session_.representing() ? 1 : 0;
    // Real steady time, not now_(): the latency is a property of the disk.
    const auto t0 = std::chrono::steady_clock::now();
    session_.answer(std::move(r));
    commit_ms_.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    reports_.push_back(rep);
  }
  itiStart_ms_ = now_();
  enter(Screen::InterTrial);
  // Open the next clip now, so the interval hides the decoder's start-up.
  if (const Stimulus* next = nextStimulus(); next && loadKey(*next) != loadedFile_) {
    player_.load(*next);
    loadedFile_ = loadKey(*next);
  }
  return true;
}

bool TrialFlow::canReplay() const {
  return screen_ == Screen::Answering && replays_ < spec_.replayLimit;
}

bool TrialFlow::replay() {
  if (!canReplay()) return false;
  ++replays_;
  answerPause_ms_ = 0;
  session_.log("replay", current_.file + " replay " + std::to_string(replays_));
  playClip();
  return true;
}

void TrialFlow::suspend(Screen to) {
  suspendedFrom_ = screen_;
  suspendStart_ms_ = now_();
  if (screen_ == Screen::Playing) player_.stop();
  enter(to);
}

void TrialFlow::resumeFromSuspend() {
  const double away = now_() - suspendStart_ms_;
  switch (suspendedFrom_) {
    case Screen::Playing:
      // An interrupted clip is heard again from its start; not a replay.
      playClip();
      break;
    case Screen::Answering:
      answerPause_ms_ += away;
      enter(Screen::Answering);
      break;
    case Screen::InterTrial:
      itiStart_ms_ += away;
      enter(Screen::InterTrial);
      break;
    default:
      enter(suspendedFrom_);
      break;
  }
}

void TrialFlow::togglePause() {
  if (screen_ == Screen::Paused) {
    session_.log("resume-pause", std::string("back to ") + screenName(suspendedFrom_));
    resumeFromSuspend();
    return;
  }
  if (screen_ == Screen::Playing || screen_ == Screen::Answering || screen_ == Screen::InterTrial) {
    session_.log("pause", std::string("during ") + screenName(screen_) + " of " + current_.file);
    suspend(Screen::Paused);
  }
}

void TrialFlow::requestAbort() {
  if (screen_ == Screen::End || screen_ == Screen::Aborted || screen_ == Screen::ConfirmAbort) return;
  if (screen_ == Screen::Paused) {
    // Abort from a pause: cancelling returns to the pause.
    suspendedFrom_ = Screen::Paused;
    enter(Screen::ConfirmAbort);
    return;
  }
  suspend(Screen::ConfirmAbort);
}

void TrialFlow::cancelAbort() {
  if (screen_ != Screen::ConfirmAbort) return;
  resumeFromSuspend();
}

void TrialFlow::confirmAbort() {
  if (screen_ != Screen::ConfirmAbort) return;
  session_.log("abort", "operator abort at trial " + std::to_string(session_.position()));
  session_.close();
  enter(Screen::Aborted);
  finished_ = true;
}

void TrialFlow::windowClosed() {
  if (finished_) return;
  if (screen_ == Screen::Playing) player_.stop();
  if (screen_ != Screen::End) {
    session_.log("abort", "window closed at trial " + std::to_string(session_.position()));
    session_.close();
    enter(Screen::Aborted);
  }
  finished_ = true;
}

bool TrialFlow::undo() {
  const bool undoable =
      screen_ == Screen::Answering || screen_ == Screen::InterTrial || screen_ == Screen::Break;
  if (!undoable || inPractice_ || session_.position() == 0) return false;
  if (!spec_.allowUndo) {
    session_.log("undo-refused", "the protocol does not allow undo (session.allow_undo = false)");
    return false;
  }
  // Store::undoLast logs the "undo" event. A break already taken at the
  // position re-reached after the repeated answer is not shown again.
  if (!session_.undo()) return false;
  startTrial();
  return true;
}

}  // namespace fala::experiment
