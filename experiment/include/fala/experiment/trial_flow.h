// The screens and trials of one subject's session, as a state machine that
// knows nothing of windows (docs/session-gui.md): instructions → practice
// trials (not scored; their answers are stored as events) → test trials (clip
// plays once, exactly one answer, committed through Session::answer) with the
// protocol's inter-trial interval, a break every N trials, an end screen.
// Operator controls: pause/resume, abort (with confirmation, keeping every
// answer), undo of the last answer where the protocol allows it.
//
// Times are milliseconds of a steady clock given by the caller (the real
// window passes std::chrono::steady_clock; tests pass a fake clock), so the
// flow is tested without a window, a sound card or a real wait.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fala/experiment/playback.h"
#include "fala/experiment/session.h"

namespace fala::experiment {

enum class Screen {
  Instructions,  ///< before anything; Enter starts
  Playing,       ///< the clip plays; the panel is disabled
  Answering,     ///< the panel takes one answer
  InterTrial,    ///< the protocol's inter-trial interval after an answer
  PracticeDone,  ///< end of practice; Enter starts the test
  Break,         ///< every break_every test trials; Enter continues
  Paused,        ///< operator pause (F9 again resumes)
  ConfirmAbort,  ///< operator asked to abort; confirm or cancel
  End,           ///< all test trials answered; Enter closes
  Aborted        ///< the session was aborted (all answers kept)
};
const char* screenName(Screen s);

struct FlowProgress {
  bool practice = false;
  int index = 0;  ///< 0-based trial index within the phase (schedule position in the test)
  int total = 0;  ///< trials in the phase
};

class TrialFlow {
 public:
  /// `practice` are the practice stimuli (practiceStimuli()), shown only to a
  /// subject who has not started the test yet. `now_ms` is a steady clock.
  TrialFlow(Session& session, const StudySpec& spec, std::vector<Stimulus> practice, ClipPlayer& player,
            std::function<double()> now_ms);

  Screen screen() const { return screen_; }
  FlowProgress progress() const;
  /// The stimulus of the trial being played or answered (practice or test).
  const Stimulus& currentStimulus() const { return current_; }
  /// The window may close: the end was acknowledged, or the session aborted.
  bool finished() const { return finished_; }

  /// Advances timers and notices the end of a clip; call every GUI tick.
  void tick();
  /// Enter on a screen that waits for it (instructions, practice done, break, end).
  void proceed();
  /// An answer (item id or kNoneAnswer) while Answering; false otherwise.
  bool answer(const std::string& item);
  bool canReplay() const;
  /// Plays the clip again while Answering, within the protocol's replay_limit.
  bool replay();

  void togglePause();
  void requestAbort();
  void cancelAbort();
  /// Closes the session as "aborted" (every answer stays in the store).
  void confirmAbort();
  /// Withdraws the last test answer (Session::undo) and replays that trial.
  /// When the protocol forbids undo the refusal is logged as an event.
  bool undo();
  /// The window was closed by its close button: an abort without confirmation.
  void windowClosed();

  /// How long each Session::answer took (the answer reaching the disk), ms.
  const std::vector<double>& commitLatencies_ms() const { return commit_ms_; }
  /// Playback report of every committed test answer, in order.
  const std::vector<PlaybackReport>& reports() const { return reports_; }
  /// Test answers of this run whose playback was faulty (flagged; docs/session-gui.md, "Honest trials").
  int faultyTrials() const { return faulty_; }
  /// Re-presentations of faulty trials answered in this run.
  int representedTrials() const { return represented_; }
  /// The fault of the last test answer ("" when its playback was fine).
  const std::string& lastFault() const { return lastFault_; }
  /// Checks each stimulus before it plays ("" when it may play, else what is
  /// wrong): a trial whose file changed since the start-up check is refused,
  /// and the session stops as aborted, every answer kept (docs/session-gui.md, "Start-up").
  void setStimulusCheck(std::function<std::string(const Stimulus&)> check) { check_ = std::move(check); }
  /// Why a trial was refused ("" when none was); the file refused.
  const std::string& refusal() const { return refusal_; }
  const std::string& refusedFile() const { return refusedFile_; }
  /// After a practice answer, during the interval: whether it was right (practice feedback).
  std::optional<bool> practiceFeedback() const {
    return screen_ == Screen::InterTrial ? practiceRight_ : std::nullopt;
  }
  /// The trial being played or answered presents a faulty trial again.
  bool representing() const { return !inPractice_ && session_.representing(); }

 private:
  bool practicePhase() const { return practiceIndex_ < static_cast<int>(practice_.size()); }
  const Stimulus* nextStimulus() const;
  void startTrial();
  void playClip();
  void nextTrial();
  void finishTest();
  void suspend(Screen to);
  void resumeFromSuspend();
  void enter(Screen s);

  Session& session_;
  const StudySpec& spec_;
  std::vector<Stimulus> practice_;
  ClipPlayer& player_;
  std::function<double()> now_;

  Screen screen_ = Screen::Instructions;
  Screen suspendedFrom_ = Screen::Instructions;
  bool inPractice_ = false;
  int practiceIndex_ = 0;
  bool finished_ = false;
  int breakShownAt_ = -1;
  Stimulus current_;
  std::string loadedFile_;

  double playStart_ms_ = 0, playEnd_ms_ = 0, itiStart_ms_ = 0, suspendStart_ms_ = 0;
  double answerPause_ms_ = 0;  ///< time paused while Answering (not part of the RT)
  std::string playStartUtc_, playEndUtc_;
  int replays_ = 0;

  std::vector<double> commit_ms_;
  std::vector<PlaybackReport> reports_;
  int faulty_ = 0, represented_ = 0;
  std::string lastFault_;
  std::function<std::string(const Stimulus&)> check_;
  std::string refusal_, refusedFile_;
  std::optional<bool> practiceRight_;
  void refuse(const std::string& problem);
};

/// The practice stimuli of a set: for each protocol practice item, its
/// stimulus at the highest SNR in the protocol's first condition that the
/// manifest holds (items with no such stimulus are skipped).
std::vector<Stimulus> practiceStimuli(const StudySpec& spec, const std::string& firstCondition);

}  // namespace fala::experiment
