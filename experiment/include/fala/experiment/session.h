// One subject's session over a study: the schedule (made and stored before the
// first trial), the current trial, answers committed one by one, undo, breaks
// and the end. The voting window and the simulated subjects both drive this
// class, so they share every rule of the store (docs/database.md).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fala/experiment/adaptive.h"
#include "fala/experiment/playback.h"
#include "fala/experiment/schedule.h"
#include "fala/experiment/store.h"
#include "fala/stimuli/protocol.h"

namespace fala::experiment {

/// What a session needs to know about its study.
struct StudySpec {
  StudyInfo info;
  uint64_t seed = 0;  ///< the protocol's study seed
  ScheduleOptions schedule;
  std::vector<Stimulus> stimuli;        ///< every test stimulus
  std::vector<std::string> itemIds;     ///< response options, in protocol order
  std::vector<std::string> itemLabels;  ///< what the buttons show (orthography)
  std::string noneLabel = "Nenhuma das anteriores";
  bool allowUndo = false;
  int breakEvery = 0;
  double interTrialInterval_s = 1.0;
  int replayLimit = 0;
  std::vector<std::string> practiceItems;
  /// The protocol's [procedure]. Adaptive: `stimuli` holds one clean clip per
  /// item × condition and the tracks set each trial's SNR (adaptive.h).
  stimuli::ProcedureSettings procedure;
  std::vector<std::string> conditionIds;  ///< the protocol's conditions, in order (one track each)
  /// Adaptive: the clean clip of an item × condition (nullptr when the set has none).
  const Stimulus* cleanStimulus(const std::string& item, const std::string& condition) const;
  /// [playback]: a test trial whose play exceeds these is flagged faulty
  /// (Response::playbackFault), and with representFaulty presented again at
  /// the end of its block, at most representLimit times.
  PlaybackTolerance playbackTolerance;
  bool representFaulty = false;
  int representLimit = 1;
};

/// The answer given for "none of the above".
inline constexpr const char* kNoneAnswer = "none";

class Session {
 public:
  /// Binds the study, enrols the subject, opens a session row owned by this
  /// process (LiveSessionError while another live process runs the subject),
  /// then makes and stores the schedule on first use (seed from the study seed
  /// and the subject code). A subject who has answered everything gets a
  /// Session that is immediately done(), with no session row (sessionId() 0).
  Session(Store& store, const StudySpec& spec, const std::string& subjectCode, const std::string& mode);

  /// Every trial answered, and no faulty one left to present again (adaptive:
  /// every track finished).
  bool done() const;
  int position() const { return position_; }  ///< the first unanswered trial
  /// The current trial presents a faulty trial again (at the end of its block:
  /// every trial of the block answered), replacing its faulty answer.
  bool representing() const { return repeat_.has_value(); }
  /// Trials of the schedule; adaptive: AdaptivePlan::totalEstimate().
  int total() const;
  const ScheduledTrial& current() const;
  const Schedule& schedule() const { return schedule_; }
  /// The adaptive tracks (nullptr for constant stimuli).
  const AdaptivePlan* adaptivePlan() const { return plan_.get(); }
  int64_t subjectId() const { return subjectId_; }
  int64_t sessionId() const { return sessionId_; }
  /// True when a break is due before the current trial.
  bool breakDue() const;

  /// Commits the answer to the current trial (subject, session, trial index,
  /// stimulus and correctness are filled here; for a re-presentation the
  /// faulty answer it supersedes) and advances.
  void answer(Response response);
  /// The subject's live answers flagged faulty (all sessions).
  std::vector<FaultyAnswer> faultyAnswers() const { return store_.faultyAnswers(subjectId_); }
  /// Withdraws the last answer where the protocol allows it (an event is
  /// recorded); returns false when not allowed or nothing to undo.
  bool undo();
  void log(const std::string& kind, const std::string& detail);
  /// Closes the session row: "completed" when done, else "aborted".
  void close();

 private:
  void startAdaptive(const std::string& subjectCode, const std::string& mode);
  /// Rebuilds the tracks from the stored answers and sets the current trial.
  void replayAdaptive();

  Store& store_;
  const StudySpec& spec_;
  Schedule schedule_;
  std::unique_ptr<AdaptivePlan> plan_;
  ScheduledTrial adaptiveCurrent_;
  uint64_t adaptiveSeed_ = 0;
  int64_t subjectId_ = 0;
  int64_t sessionId_ = 0;
  int position_ = 0;
  std::optional<FaultyAnswer> repeat_;  ///< the faulty answer the current trial presents again
  std::map<int, int> blockEnd_;         ///< block → one past its last schedule position
  bool closed_ = false;

  /// The current trial from the store: the first unanswered one, or a faulty
  /// trial of a finished block to present again.
  void refresh();
};

}  // namespace fala::experiment
