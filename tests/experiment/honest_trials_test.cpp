// Honest trials (issue 15, part 4): the flagging rule of a faulty playback on
// a fake clock (the pacer's own rule deciding the drops), and a session with
// injected faults through the trial flow: flagged answers stored as such,
// re-presented at the end of their block, kept when superseded, found again
// after a crash, and left out by `fala analyze` unless asked.
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "fala/core/files.h"
#include "fala/experiment/frame_pacing.h"
#include "fala/experiment/trial_flow.h"

#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;

// ---- the rule, on a fake clock ----

/// One play of `frames` frames at `fps` paced by nextPacedFrame on a fake
/// audio clock: each frame takes `lead_s` to prepare and appears at its time
/// or, when the clock is already past, at once; `stall_s` is added to the
/// clock before frame `stallAt` (the host took the CPU away).
std::vector<FrameRecord> pacedPlay(int64_t frames, media::FrameRate fps, double lead_s, int64_t stallAt,
                                   double stall_s) {
  std::vector<FrameRecord> out(static_cast<size_t>(frames));
  for (int64_t k = 0; k < frames; ++k) out[static_cast<size_t>(k)].k = k;
  double now = -lead_s;  // frame 0 is prepared before the audio starts (pre-roll)
  int64_t next = 0;
  bool stalled = false;
  while (next < frames) {
    if (!stalled && stallAt >= 0 && next >= stallAt) {
      now += stall_s;
      stalled = true;
    }
    const PacingStep step = nextPacedFrame(next, frames, now, lead_s, fps);
    const int64_t k = step.frame;
    now = std::max(now + lead_s, fps.frameTime_s(k));  // prepared, then swapped at its time
    out[static_cast<size_t>(k)].shown_s = now;
    next = k + 1;
  }
  return out;
}

const media::FrameRate kFps{30, 1};
const PlaybackTolerance kStrict{0, 0, 45.0};

TEST(PlaybackFault, ASmoothPlayIsNotFaulty) {
  const PlaybackReport r = summarizePlayback(pacedPlay(45, kFps, 0.008, -1, 0), kFps);
  EXPECT_EQ(r.droppedFrames, 0);
  EXPECT_EQ(r.lateFrames, 0);
  EXPECT_LT(r.avOffsetMax_ms, 1e-9);
  EXPECT_EQ(playbackFault(r, kStrict), "");
}

TEST(PlaybackFault, AStallThatDropsFramesIsFlaggedWithWhatItExceeded) {
  // 150 ms away before frame 10: frames 10 … 14 are due meanwhile; the pacer
  // drops those that can no longer be on screen before their successor.
  const PlaybackReport r = summarizePlayback(pacedPlay(45, kFps, 0.008, 10, 0.150), kFps);
  ASSERT_GT(r.droppedFrames, 0);
  const std::string fault = playbackFault(r, kStrict);
  EXPECT_NE(fault.find(std::to_string(r.droppedFrames) + " dropped frame(s) (at most 0)"), std::string::npos)
      << fault;
  // Within a tolerance that allows those drops and that offset, the same play is fine.
  const PlaybackTolerance lenient{r.droppedFrames, r.lateFrames, r.avOffsetMax_ms};
  EXPECT_EQ(playbackFault(r, lenient), "");
  // One frame fewer allowed: faulty again (the limit is "at most").
  EXPECT_NE(playbackFault(r, {r.droppedFrames - 1, r.lateFrames, r.avOffsetMax_ms}), "");
}

TEST(PlaybackFault, ALateFrameAndAnOffsetBeyondTheToleranceAreEachNamed) {
  // Frame 5 appears 50 ms after its time (late: more than one 33.3-ms period), nothing dropped.
  std::vector<FrameRecord> frames;
  for (int64_t k = 0; k < 30; ++k) frames.push_back({k, kFps.frameTime_s(k) + (k == 5 ? 0.050 : 0.0005)});
  const PlaybackReport r = summarizePlayback(frames, kFps);
  EXPECT_EQ(r.droppedFrames, 0);
  EXPECT_EQ(r.lateFrames, 1);
  const std::string fault = playbackFault(r, kStrict);
  EXPECT_NE(fault.find("1 late frame(s) (at most 0)"), std::string::npos) << fault;
  EXPECT_NE(fault.find("A/V offset 50.0 ms (at most 45)"), std::string::npos) << fault;
  EXPECT_EQ(fault.find("dropped"), std::string::npos) << fault;
  // 30 ms is not late (under a 33.3-ms period) and within 45 ms: fine.
  frames[5].shown_s = kFps.frameTime_s(5) + 0.030;
  EXPECT_EQ(playbackFault(summarizePlayback(frames, kFps), kStrict), "");
  // A play that never showed a frame.
  std::vector<FrameRecord> none(10);
  for (int64_t k = 0; k < 10; ++k) none[static_cast<size_t>(k)].k = k;
  EXPECT_NE(playbackFault(summarizePlayback(none, kFps), {100, 100, 1000}).find("no frame shown"),
            std::string::npos);
}

// ---- a session with injected faults ----

/// A player on the fake clock whose plays are faulty for the clip files in `faulty`
/// (each such file once: its re-presentation plays well) or, with `always`, every time.
class FaultInjectingPlayer : public ClipPlayer {
 public:
  explicit FaultInjectingPlayer(const double& now) : now_(now) {}
  void load(const Stimulus& s) override { loaded_ = s.file; }
  void play() override {
    start_ = now_;
    stopped_ = false;
    played.push_back(loaded_);
    faultyPlay_ = always.count(loaded_) || faulty.erase(loaded_) > 0;
  }
  bool playing() override { return !stopped_ && now_ - start_ < 800; }
  void stop() override { stopped_ = true; }
  PlaybackReport report() const override {
    // 24 frames, 2 of them dropped behind a stall when faulty.
    std::vector<FrameRecord> frames;
    for (int64_t k = 0; k < 24; ++k)
      frames.push_back(
          {k, faultyPlay_ && (k == 7 || k == 8) ? std::nullopt : std::optional<double>(kFps.frameTime_s(k))});
    return summarizePlayback(frames, kFps);
  }
  std::set<std::string> faulty, always;
  std::vector<std::string> played;

 private:
  const double& now_;
  double start_ = 0;
  bool stopped_ = true, faultyPlay_ = false;
  std::string loaded_;
};

// 2 items × 2 SNRs × 2 conditions, blocked by condition: two blocks of 4.
StudySpec blockedSpec(bool represent) {
  StudySpec s;
  s.info = {"honest", "p-hash", "m-hash"};
  s.seed = 9;
  s.schedule.blockByCondition = true;
  for (const char* c : {"A", "TH"})
    for (const char* item : {"papa", "pipi"})
      for (double snr : {0.0, -12.0})
        s.stimuli.push_back(
            {std::string(item) + "_" + std::to_string(int(snr)) + "_" + c + ".mkv", item, c, snr, "x"});
  s.itemIds = {"papa", "pipi"};
  s.itemLabels = {"PAPA", "PIPI"};
  s.interTrialInterval_s = 0.1;
  s.representFaulty = represent;
  return s;
}

struct Rig {
  Rig(const fs::path& db, const StudySpec& s)
      : spec(s),
        store(db),
        session(store, spec, "S01", "test"),
        player(now),
        flow(session, spec, {}, player, [this] { return now; }) {}
  void tickUntil(Screen target) {
    for (int i = 0; i < 10000 && flow.screen() != target && !flow.finished(); ++i) {
      now += 10;
      flow.tick();
    }
  }
  /// Answers every trial (correctly) until the end screen.
  void answerAll(int max = 100) {
    for (int i = 0; i < max && flow.screen() != Screen::End; ++i) {
      tickUntil(Screen::Answering);
      if (flow.screen() != Screen::Answering) break;
      now += 300;
      flow.answer(flow.currentStimulus().item);
    }
  }
  StudySpec spec;
  Store store;
  Session session;
  double now = 0;
  FaultInjectingPlayer player;
  TrialFlow flow;
};

std::string sqlText(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr);
  std::string out = "(none)";
  if (sqlite3_step(st) == SQLITE_ROW && sqlite3_column_text(st, 0))
    out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

TEST(HonestTrials, AFaultyTrialIsPresentedAgainAtTheEndOfItsBlockAndItsFaultyAnswerKept) {
  const fs::path db = test::scratchDir("honest-represent") / "study.db";
  Rig r(db, blockedSpec(true));
  const Schedule& sched = r.session.schedule();
  ASSERT_EQ(sched.trials.size(), 8u);
  const ScheduledTrial second = sched.trials[1];
  const int firstBlock = sched.trials[0].block;
  r.player.faulty = {second.stimulus.file};
  r.flow.proceed();
  r.answerAll();
  ASSERT_EQ(r.flow.screen(), Screen::End);
  // Played: the four trials of the first block, the faulty one again, then the second block.
  ASSERT_EQ(r.player.played.size(), 9u);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(r.player.played[static_cast<size_t>(i)], sched.trials[i].stimulus.file);
  EXPECT_EQ(r.player.played[4], second.stimulus.file);
  for (int i = 4; i < 8; ++i)
    EXPECT_EQ(r.player.played[static_cast<size_t>(i) + 1], sched.trials[i].stimulus.file);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(sched.trials[i].block, firstBlock);
  EXPECT_EQ(r.flow.faultyTrials(), 1);
  EXPECT_EQ(r.flow.representedTrials(), 1);
  // Stored: 8 live answers, none faulty; the faulty one kept (undone = 2) with its fault.
  const auto rows = r.store.trials();
  EXPECT_EQ(rows.size(), 8u);
  for (const TrialRow& row : rows) EXPECT_EQ(row.response.playbackFault, "") << row.response.trial;
  EXPECT_EQ(sqlText(db, "SELECT count(*) FROM responses WHERE undone = 2 AND trial = 1"), "1");
  EXPECT_EQ(sqlText(db, "SELECT playback_fault FROM responses WHERE undone = 2"),
            "2 dropped frame(s) (at most 0)");
  EXPECT_TRUE(r.session.done());
}

TEST(HonestTrials, WithoutReRepresentationTheFaultyAnswerStaysFlaggedAndAnalysisLeavesItOut) {
  const fs::path dir = test::scratchDir("honest-flagged");
  const fs::path db = dir / "study.db";
  {
    Rig r(db, blockedSpec(false));
    const Schedule& sched = r.session.schedule();
    r.player.faulty = {sched.trials[2].stimulus.file, sched.trials[6].stimulus.file};
    r.flow.proceed();
    r.answerAll();
    ASSERT_EQ(r.flow.screen(), Screen::End);
    EXPECT_EQ(r.player.played.size(), 8u);  // nothing presented again
    EXPECT_EQ(r.flow.faultyTrials(), 2);
    EXPECT_EQ(r.flow.representedTrials(), 0);
    r.flow.proceed();
  }
  EXPECT_EQ(sqlText(db, "SELECT count(*) FROM responses WHERE playback_fault != '' AND undone = 0"), "2");
  // fala analyze: 6 trials analysed by default, the 2 flagged counted per subject and condition.
  const fs::path out = dir / "report";
  auto a =
      test::runFala({"analyze", db.string(), "-o", out.string(), "--reference", "A", "--bootstrap", "0"});
  ASSERT_EQ(a.exitCode, 0) << a.err;
  nlohmann::json j = nlohmann::json::parse(readFile(out / "results.json"));
  EXPECT_EQ(j["trials"], 6);
  EXPECT_EQ(j["faulty_playback"]["trials"], 2);
  EXPECT_EQ(j["faulty_playback"]["included"], false);
  ASSERT_EQ(j["faulty_playback"]["by_subject_condition"].size(), 2u);  // one in each block (condition)
  for (const auto& row : j["faulty_playback"]["by_subject_condition"]) {
    EXPECT_EQ(row["subject"], "S01");
    EXPECT_EQ(row["trials"], 1);
  }
  EXPECT_NE(a.err.find("subject S01, condition A: 1 trial(s) with a faulty playback (left out)"),
            std::string::npos)
      << a.err;
  // Asked for, they are analysed.
  a = test::runFala({"analyze", db.string(), "-o", (dir / "report-all").string(), "--reference", "A",
                     "--bootstrap", "0", "--include-faulty-playback"});
  ASSERT_EQ(a.exitCode, 0) << a.err;
  j = nlohmann::json::parse(readFile(dir / "report-all" / "results.json"));
  EXPECT_EQ(j["trials"], 8);
  EXPECT_EQ(j["faulty_playback"]["included"], true);
}

TEST(HonestTrials, AReRepresentationThatFailsAgainIsNotRepeatedBeyondTheLimitAndSurvivesACrash) {
  const fs::path db = test::scratchDir("honest-resume") / "study.db";
  StudySpec spec = blockedSpec(true);
  std::string always;
  {
    Rig r(db, spec);
    always = r.session.schedule().trials[3].stimulus.file;  // the first block's last trial
    r.player.always = {always};
    r.flow.proceed();
    // Answer the first block only, then "crash" (the objects go away without closing the session).
    for (int i = 0; i < 4; ++i) {
      r.tickUntil(Screen::Answering);
      r.now += 300;
      ASSERT_TRUE(r.flow.answer(r.flow.currentStimulus().item));
    }
    EXPECT_TRUE(r.session.representing());
  }
  Rig r(db, spec);
  r.player.always = {always};
  // On resume the session presents the faulty trial first.
  EXPECT_TRUE(r.session.representing());
  EXPECT_EQ(r.session.current().stimulus.file, always);
  r.flow.proceed();
  r.answerAll();
  ASSERT_EQ(r.flow.screen(), Screen::End);
  EXPECT_EQ(r.player.played.front(), always);
  EXPECT_EQ(std::count(r.player.played.begin(), r.player.played.end(), always), 1);  // limit 1
  // Two answers of that trial: the first superseded, the second live and still flagged.
  EXPECT_EQ(sqlText(db, "SELECT count(*) FROM responses WHERE trial = 3 AND undone = 2"), "1");
  EXPECT_EQ(
      sqlText(db, "SELECT count(*) FROM responses WHERE trial = 3 AND undone = 0 AND playback_fault != ''"),
      "1");
  EXPECT_EQ(r.store.trials().size(), 8u);
  EXPECT_TRUE(r.session.done());
}

}  // namespace
}  // namespace fala::experiment
