// The voting window's state machine (TrialFlow) with a fake clock and a fake
// player: no window, no sound card, no real waiting.
#include <optional>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "fala/experiment/trial_flow.h"

#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;

// A player whose clips last `clip_ms` of the fake clock.
class FakePlayer : public ClipPlayer {
 public:
  FakePlayer(const double& now, double clip_ms) : now_(now), clip_ms_(clip_ms) {}
  void load(const Stimulus& s) override { loads.push_back(s.file); }
  void play() override {
    start_ = now_;
    stopped_ = false;
    ++plays;
  }
  bool playing() override { return !stopped_ && now_ - start_ < clip_ms_; }
  void stop() override { stopped_ = true; }
  PlaybackReport report() const override {
    PlaybackReport r;
    r.avOffsetMean_ms = 0.5;
    r.avOffsetMax_ms = 1.5;
    r.droppedFrames = 1;
    r.frameLog = "[[0,0.50]]";
    return r;
  }
  std::vector<std::string> loads;
  int plays = 0;

 private:
  const double& now_;
  double clip_ms_;
  double start_ = 0;
  bool stopped_ = true;
};

/// The frame log stored with a trial (Store::trials() does not read it back).
std::string storedFrameLog(const fs::path& db, int trial) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(h, "SELECT frame_log FROM responses WHERE trial = ?", -1, &st, nullptr);
  sqlite3_bind_int(st, 1, trial);
  std::string out = "(no row)";
  if (sqlite3_step(st) == SQLITE_ROW) out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

StudySpec spec3x2(bool allowUndo, int breakEvery, int replayLimit = 0) {
  StudySpec s;
  s.info = {"flow", "p-hash", "m-hash"};
  s.seed = 5;
  s.schedule.maxRunCondition = 0;
  s.schedule.maxRunSnr = 0;
  for (const char* item : {"papa", "pipi", "pupu"})
    for (const char* c : {"A", "TH"})
      for (double snr : {0.0, -12.0})
        s.stimuli.push_back(
            {std::string(item) + "_" + std::to_string(int(snr)) + "_" + c + ".mkv", item, c, snr, "x"});
  s.itemIds = {"papa", "pipi", "pupu"};
  s.itemLabels = {"PAPA", "PIPI", "PUPU"};
  s.allowUndo = allowUndo;
  s.breakEvery = breakEvery;
  s.interTrialInterval_s = 0.5;
  s.replayLimit = replayLimit;
  s.practiceItems = {"pipi", "papa"};
  return s;
}

struct Rig {
  explicit Rig(StudySpec s, const std::string& subject = "S01")
      : spec(std::move(s)),
        store(dir / "study.db"),
        session(store, spec, subject, "test"),
        player(now, 1000.0),
        flow(session, spec, practiceStimuli(spec, "A"), player, [this] { return now; }) {}
  /// Advances the fake clock in 10 ms ticks until the screen is `s` (max 60 s).
  void runUntil(Screen s) {
    for (int i = 0; i < 6000 && flow.screen() != s; ++i) {
      now += 10;
      flow.tick();
    }
    ASSERT_EQ(flow.screen(), s) << "stuck at " << screenName(flow.screen());
  }
  /// Plays the current clip to its end and answers after `rt_ms`.
  void answerCurrent(const std::string& answer, double rt_ms = 400) {
    runUntil(Screen::Answering);
    now += rt_ms;
    ASSERT_TRUE(flow.answer(answer));
  }

  fs::path dir = test::scratchDir("flow");
  StudySpec spec;
  Store store;
  Session session;
  double now = 1000;
  FakePlayer player;
  TrialFlow flow;
};

TEST(TrialFlow, PracticeStimuliAreTheHighestSnrOfTheFirstCondition) {
  const StudySpec s = spec3x2(false, 0);
  const std::vector<Stimulus> p = practiceStimuli(s, "A");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].file, "pipi_0_A.mkv");
  EXPECT_EQ(p[1].file, "papa_0_A.mkv");
}

TEST(TrialFlow, PracticeIsNotStoredAsResponsesButAsEvents) {
  Rig r(spec3x2(false, 0));
  EXPECT_EQ(r.flow.screen(), Screen::Instructions);
  EXPECT_FALSE(r.flow.answer("papa"));  // nothing to answer yet
  r.flow.proceed();
  EXPECT_TRUE(r.flow.progress().practice);
  EXPECT_EQ(r.flow.screen(), Screen::Playing);
  EXPECT_FALSE(r.flow.answer("papa"));  // the panel is closed while the clip plays
  r.answerCurrent("pipi");
  EXPECT_FALSE(r.flow.answer("pipi"));  // exactly one answer per trial
  r.answerCurrent("none");
  r.runUntil(Screen::PracticeDone);
  EXPECT_TRUE(r.store.trials().empty());
  EXPECT_EQ(r.store.countEvents("practice-answer"), 2);
  EXPECT_EQ(r.session.position(), 0);
  r.flow.proceed();
  EXPECT_FALSE(r.flow.progress().practice);
  r.answerCurrent(r.flow.currentStimulus().item, 700);
  const auto rows = r.store.trials();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].response.correct);
  EXPECT_NEAR(rows[0].response.rtFromEnd_ms, 700, 1e-6);
  EXPECT_NEAR(rows[0].response.rtFromStart_ms, 1700, 10 + 1e-6);  // clip 1000 ms, 10 ms tick
  EXPECT_EQ(rows[0].response.droppedFrames, 1);
  EXPECT_EQ(storedFrameLog(r.dir / "study.db", 0), "[[0,0.50]]");
}

TEST(TrialFlow, WholeScheduleWithBreaksEveryNAndInterTrialInterval) {
  Rig r(spec3x2(false, 5));
  r.flow.proceed();
  r.answerCurrent("pipi");
  r.answerCurrent("papa");
  r.runUntil(Screen::PracticeDone);
  r.flow.proceed();
  int breaks = 0;
  while (r.flow.screen() != Screen::End) {
    if (r.flow.screen() == Screen::Break) {
      EXPECT_EQ(r.session.position() % 5, 0);
      ++breaks;
      r.flow.proceed();
      continue;
    }
    const double before = r.now;
    r.answerCurrent(r.flow.currentStimulus().item);
    // The next clip does not start before the inter-trial interval has passed.
    const double answeredAt = r.now;
    if (r.session.done()) break;
    while (r.flow.screen() == Screen::InterTrial) {
      r.now += 10;
      r.flow.tick();
    }
    EXPECT_GE(r.now - answeredAt, 500 - 1e-9);
    EXPECT_GT(r.now, before);
  }
  r.runUntil(Screen::End);
  EXPECT_EQ(breaks, 2);  // before trials 5 and 10 of 12
  EXPECT_EQ(r.store.countEvents("break"), 2);
  EXPECT_EQ(static_cast<int>(r.store.trials().size()), 12);
  EXPECT_EQ(r.flow.commitLatencies_ms().size(), 12u);
  EXPECT_FALSE(r.flow.finished());
  r.flow.proceed();
  EXPECT_TRUE(r.flow.finished());
}

TEST(TrialFlow, UndoRefusedAndLoggedWhenTheProtocolForbidsIt) {
  Rig r(spec3x2(false, 0));
  r.flow.proceed();
  r.answerCurrent("pipi");
  r.answerCurrent("papa");
  r.runUntil(Screen::PracticeDone);
  r.flow.proceed();
  r.answerCurrent("pupu");
  EXPECT_FALSE(r.flow.undo());
  EXPECT_EQ(r.store.countEvents("undo-refused"), 1);
  EXPECT_EQ(r.store.trials().size(), 1u);
  EXPECT_EQ(r.session.position(), 1);
}

TEST(TrialFlow, UndoWithdrawsOnlyTheLastAnswerAndReplaysThatTrial) {
  Rig r(spec3x2(true, 0));
  r.flow.proceed();
  r.answerCurrent("pipi");
  EXPECT_FALSE(r.flow.undo());  // practice answers cannot be undone (and are not stored)
  r.answerCurrent("papa");
  r.runUntil(Screen::PracticeDone);
  r.flow.proceed();
  r.answerCurrent("pupu");
  r.answerCurrent("none");
  const std::string secondFile = r.session.schedule().trials[1].stimulus.file;
  ASSERT_EQ(r.flow.screen(), Screen::InterTrial);
  EXPECT_TRUE(r.flow.undo());
  EXPECT_EQ(r.flow.screen(), Screen::Playing);
  EXPECT_EQ(r.flow.currentStimulus().file, secondFile);
  EXPECT_EQ(r.session.position(), 1);
  EXPECT_EQ(r.store.countEvents("undo"), 1);
  r.answerCurrent("papa");
  const auto rows = r.store.trials();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].response.answer, "pupu");  // the earlier answer is untouched
  EXPECT_EQ(rows[1].response.answer, "papa");  // the undone "none" is replaced
}

TEST(TrialFlow, AbortKeepsEveryAnswerAndClosesTheSessionAsAborted) {
  const StudySpec spec = spec3x2(false, 0);
  Rig r(spec);
  r.flow.proceed();
  r.answerCurrent("pipi");
  r.answerCurrent("papa");
  r.runUntil(Screen::PracticeDone);
  r.flow.proceed();
  for (int i = 0; i < 3; ++i) r.answerCurrent("pupu");
  r.runUntil(Screen::Playing);
  r.flow.requestAbort();
  EXPECT_EQ(r.flow.screen(), Screen::ConfirmAbort);
  r.flow.cancelAbort();
  EXPECT_EQ(r.flow.screen(), Screen::Playing);  // the interrupted clip starts again
  r.flow.requestAbort();
  r.flow.confirmAbort();
  EXPECT_EQ(r.flow.screen(), Screen::Aborted);
  EXPECT_TRUE(r.flow.finished());
  EXPECT_EQ(r.store.trials().size(), 3u);
  EXPECT_EQ(r.store.countEvents("abort"), 1);
}

TEST(TrialFlow, ResumedSubjectSkipsPracticeAndStartsAtTheFirstUnansweredTrial) {
  const StudySpec spec = spec3x2(false, 0);
  const fs::path dir = test::scratchDir("flow-resume");
  {
    Store store(dir / "study.db");
    Session session(store, spec, "S07", "test");
    double now = 0;
    FakePlayer player(now, 100);
    TrialFlow flow(session, spec, practiceStimuli(spec, "A"), player, [&] { return now; });
    flow.proceed();
    for (int answered = 0; answered < 2 + 4;) {  // 2 practice + 4 test answers, then the "crash"
      now += 10;
      flow.tick();
      if (flow.screen() == Screen::PracticeDone) flow.proceed();
      if (flow.screen() == Screen::Answering) answered += flow.answer("papa");
    }
  }  // no close(): as after kill -9
  Store store(dir / "study.db");
  Session session(store, spec, "S07", "test");
  EXPECT_EQ(session.position(), 4);
  double now = 0;
  FakePlayer player(now, 100);
  TrialFlow flow(session, spec, practiceStimuli(spec, "A"), player, [&] { return now; });
  flow.proceed();
  EXPECT_FALSE(flow.progress().practice);
  EXPECT_EQ(flow.screen(), Screen::Playing);
  EXPECT_EQ(flow.currentStimulus().file, session.schedule().trials[4].stimulus.file);
  EXPECT_EQ(flow.progress().index, 4);
}

TEST(TrialFlow, PauseStopsTheClockOfTheAnswerAndTheInterval) {
  Rig r(spec3x2(false, 0));
  r.flow.proceed();
  r.answerCurrent("pipi");
  r.answerCurrent("papa");
  r.runUntil(Screen::PracticeDone);
  r.flow.proceed();
  r.runUntil(Screen::Answering);
  r.now += 200;
  r.flow.togglePause();
  EXPECT_EQ(r.flow.screen(), Screen::Paused);
  EXPECT_FALSE(r.flow.answer("papa"));
  r.now += 60000;  // a one-minute pause
  r.flow.tick();
  EXPECT_EQ(r.flow.screen(), Screen::Paused);
  r.flow.togglePause();
  r.now += 300;
  ASSERT_TRUE(r.flow.answer("papa"));
  EXPECT_NEAR(r.store.trials()[0].response.rtFromEnd_ms, 500, 1e-6);
  EXPECT_EQ(r.store.countEvents("pause"), 1);
}

TEST(TrialFlow, ReplaysAreLimitedAndCounted) {
  Rig r(spec3x2(false, 0, 1));
  r.flow.proceed();
  r.answerCurrent("pipi");
  r.answerCurrent("papa");
  r.runUntil(Screen::PracticeDone);
  r.flow.proceed();
  r.runUntil(Screen::Answering);
  const int plays = r.player.plays;
  EXPECT_TRUE(r.flow.replay());
  EXPECT_EQ(r.player.plays, plays + 1);
  r.runUntil(Screen::Answering);
  EXPECT_FALSE(r.flow.canReplay());
  EXPECT_FALSE(r.flow.replay());
  ASSERT_TRUE(r.flow.answer("papa"));
  EXPECT_EQ(r.store.trials()[0].response.replays, 1);
}

}  // namespace
}  // namespace fala::experiment
