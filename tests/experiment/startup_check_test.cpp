// The start-up check and the operator texts (issue 15, part 5): each
// stimulus file hashed in full once and recorded, later starts by size, mtime
// and inode with the full hash in the background, a changed file refused
// before its trial (the session stops, every answer kept), and the session
// window's texts from the protocol, the operator's in one language.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <thread>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/experiment/session_texts.h"
#include "fala/experiment/stimulus_check.h"
#include "fala/experiment/store.h"
#include "fala/experiment/trial_flow.h"
#include "fala/stimuli/protocol.h"

#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;

/// A folder of `n` small files standing in for clips, and their stimuli.
std::vector<Stimulus> writeFiles(const fs::path& dir, int n) {
  std::vector<Stimulus> out;
  for (int i = 0; i < n; ++i) {
    const std::string file = "clip" + std::to_string(i) + ".mkv";
    test::writeText(dir / file, std::string(5000 + i, static_cast<char>('a' + i % 26)));
    out.push_back({file, "papa", "A", 0.0, sha256File(dir / file)});
  }
  return out;
}

/// Overwrites a file in place with bytes of the same size, then gives it back
/// its modification time: size, mtime and inode all unchanged (tampering
/// that only the full hash can find).
void tamperKeepingStamp(const fs::path& p) {
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  std::string bytes = readFile(p);
  bytes[bytes.size() / 2] ^= 0x5a;
  const int fd = ::open(p.c_str(), O_WRONLY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::pwrite(fd, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
  const timespec times[2] = {st.st_atim, st.st_mtim};
  ASSERT_EQ(::futimens(fd, times), 0);
  ::close(fd);
}

std::map<std::string, StimulusCheckRecord> byFile(const std::vector<StimulusCheckRecord>& records) {
  std::map<std::string, StimulusCheckRecord> out;
  for (const StimulusCheckRecord& r : records) out[r.file] = r;
  return out;
}

/// Waits (polling; no time is asserted) until the background has hashed every file.
void waitForBackground(const StimulusChecker& c, size_t files) {
  for (int i = 0; i < 20000 && c.fullyChecked() < files; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

TEST(StartupCheck, EachFileIsHashedOnceThenCheckedByStampWithTheHashInTheBackground) {
  const fs::path dir = test::scratchDir("startup-once");
  const std::vector<Stimulus> stimuli = writeFiles(dir, 12);
  StimulusChecker first(dir, stimuli, {});
  size_t calls = 0, lastDone = 0;
  const auto records = first.checkAtStart([&](size_t done, size_t total) {
    ++calls;
    lastDone = done;
    EXPECT_EQ(total, 12u);
  });
  EXPECT_EQ(first.hashedAtStart(), 12u);
  EXPECT_EQ(records.size(), 12u);
  EXPECT_EQ(calls, 12u);
  EXPECT_EQ(lastDone, 12u);
  // The next start: nothing hashed before the first trial, all of it afterwards.
  StimulusChecker later(dir, stimuli, byFile(records));
  EXPECT_TRUE(later.checkAtStart().empty());
  EXPECT_EQ(later.hashedAtStart(), 0u);
  EXPECT_EQ(later.fullyChecked(), 0u);
  later.startBackground({"clip5.mkv", "clip2.mkv"});
  waitForBackground(later, 12);
  EXPECT_EQ(later.fullyChecked(), 12u);
  for (const Stimulus& s : stimuli) EXPECT_EQ(later.verify(s.file), "") << s.file;
  // With the records ignored (--full-check), every file is hashed again.
  StimulusChecker full(dir, stimuli, byFile(records), true);
  full.checkAtStart();
  EXPECT_EQ(full.hashedAtStart(), 12u);
}

TEST(StartupCheck, AFileChangedWithItsStampKeptIsFoundByTheFullHashAndRefused) {
  const fs::path dir = test::scratchDir("startup-tamper");
  const std::vector<Stimulus> stimuli = writeFiles(dir, 6);
  const auto records = StimulusChecker(dir, stimuli, {}).checkAtStart();
  tamperKeepingStamp(dir / "clip3.mkv");
  ASSERT_EQ(fileStamp(dir / "clip3.mkv"), records[3].stamp);
  StimulusChecker later(dir, stimuli, byFile(records));
  later.checkAtStart();  // the stamps match: the session starts
  // Without the background: verify hashes the file itself before its trial.
  EXPECT_NE(later.verify("clip3.mkv").find("sha256 differs): clip3.mkv"), std::string::npos);
  EXPECT_EQ(later.verify("clip2.mkv"), "");
  // With it: the same verdict.
  StimulusChecker again(dir, stimuli, byFile(records));
  again.checkAtStart();
  again.startBackground({});
  waitForBackground(again, 6);
  EXPECT_NE(again.verify("clip3.mkv").find("clip3.mkv"), std::string::npos);
}

TEST(StartupCheck, AFileChangedAfterTheStartOrMissingAtTheStartIsNamed) {
  const fs::path dir = test::scratchDir("startup-changed");
  const std::vector<Stimulus> stimuli = writeFiles(dir, 4);
  StimulusChecker c(dir, stimuli, {});
  const auto records = c.checkAtStart();
  test::writeText(dir / "clip1.mkv", "another clip altogether");
  EXPECT_NE(c.verify("clip1.mkv").find("changed since the start-up check"), std::string::npos);
  fs::remove(dir / "clip2.mkv");
  EXPECT_NE(c.verify("clip2.mkv").find("missing since the start-up check: clip2.mkv"), std::string::npos);
  // At the next start both are found before anything begins (one error listing both).
  try {
    StimulusChecker(dir, stimuli, byFile(records)).checkAtStart();
    FAIL() << "a set with a changed and a missing file started";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 stimulus file(s) do not match the manifest"), std::string::npos) << what;
    EXPECT_NE(what.find("missing: clip2.mkv"), std::string::npos) << what;
    EXPECT_NE(what.find("sha256 differs): clip1.mkv"), std::string::npos) << what;
  }
}

TEST(StartupCheck, TheStoreKeepsTheRecordsAndForgetsARefusedFile) {
  const fs::path dir = test::scratchDir("startup-store");
  const std::vector<Stimulus> stimuli = writeFiles(dir, 3);
  const auto records = StimulusChecker(dir, stimuli, {}).checkAtStart();
  {
    Store store(dir / "study.db");
    store.saveStimulusChecks(records);
  }
  Store store(dir / "study.db");
  auto known = store.stimulusChecks();
  ASSERT_EQ(known.size(), 3u);
  EXPECT_EQ(known["clip1.mkv"].stamp, records[1].stamp);
  EXPECT_EQ(known["clip1.mkv"].sha256, stimuli[1].sha256);
  store.forgetStimulusCheck("clip1.mkv");
  EXPECT_EQ(store.stimulusChecks().count("clip1.mkv"), 0u);
}

// A trial whose file is refused stops the session as aborted with every answer kept.
class NullPlayer : public ClipPlayer {
 public:
  explicit NullPlayer(const double& now) : now_(now) {}
  void load(const Stimulus&) override {}
  void play() override { start_ = now_; }
  bool playing() override { return now_ - start_ < 500; }
  void stop() override {}
  PlaybackReport report() const override { return {}; }

 private:
  const double& now_;
  double start_ = 0;
};

TEST(StartupCheck, ATrialWhoseFileChangedIsRefusedAndTheSessionStopsKeepingEveryAnswer) {
  const fs::path dir = test::scratchDir("startup-refuse");
  StudySpec spec;
  spec.info = {"refuse", "p", "m"};
  spec.seed = 3;
  spec.schedule.maxRunCondition = 0;
  spec.schedule.maxRunSnr = 0;
  for (int i = 0; i < 6; ++i) {
    const std::string item = "i" + std::to_string(i);
    spec.stimuli.push_back({"c" + std::to_string(i) + ".mkv", item, i % 2 ? "A" : "B", -i * 3.0, "x"});
    spec.itemIds.push_back(item);
    spec.itemLabels.push_back(item);
  }
  spec.interTrialInterval_s = 0.1;
  Store store(dir / "study.db");
  Session session(store, spec, "S01", "test");
  double now = 0;
  NullPlayer player(now);
  TrialFlow flow(session, spec, {}, player, [&now] { return now; });
  const std::string bad = session.schedule().trials[2].stimulus.file;
  flow.setStimulusCheck([&bad](const Stimulus& s) { return s.file == bad ? "changed: " + s.file : ""; });
  flow.proceed();
  for (int guard = 0; guard < 10000 && !flow.finished(); ++guard) {
    now += 10;
    flow.tick();
    if (flow.screen() == Screen::Answering) flow.answer(flow.currentStimulus().item);
  }
  ASSERT_TRUE(flow.finished());
  EXPECT_EQ(flow.screen(), Screen::Aborted);
  EXPECT_EQ(flow.refusal(), "changed: " + bad);
  EXPECT_EQ(flow.refusedFile(), bad);
  EXPECT_EQ(store.trials().size(), 2u);  // the two trials before it, kept
  EXPECT_EQ(store.countEvents("stimulus-refused"), 1);
  EXPECT_EQ(store.firstUnanswered(session.subjectId()), 2);  // a later run resumes at it
}

// ---- texts ----

stimuli::Protocol protocolWith(const std::string& texts) {
  const std::string toml =
      "[study]\nid = \"texts\"\ntitle = \"t\"\nseed = 1\n\n[carrier]\ntext = \"Eu falo\"\n"
      "transcription = \"ew ˈfalʊ\"\n\n[[items]]\nid = \"papa\"\northography = \"PAPA\"\ntranscription = "
      "\"ˈpapɐ\"\n\n[speech]\nsource = \"tts\"\n\n[noise]\nsnrs_db = [0]\n\n[[conditions]]\nid = \"A\"\n"
      "kind = \"audio-only\"\n\n" +
      texts;
  return stimuli::parseProtocol(toml, "texts.toml", ".");
}

/// Words of English operator texts that a Portuguese operator text never holds.
bool looksEnglish(const std::string& t) {
  for (const char* w : {"Operator", "abort", "Abort", "saved", "resume", "Checking", "files", "Session"})
    if (t.find(w) != std::string::npos) return true;
  return false;
}

TEST(SessionTexts, TheOperatorsTextsAreInOneLanguageAndTheSubjectsComeFromTheProtocol) {
  const WindowTexts pt = windowTexts(protocolWith(""));
  for (const std::string* t :
       {&pt.operatorKeys, &pt.pausedOperator, &pt.confirmAbortTitle, &pt.confirmAbort, &pt.abortedTitle,
        &pt.aborted, &pt.checkingTitle, &pt.checking, &pt.refusedTitle})
    EXPECT_FALSE(looksEnglish(*t)) << *t;
  EXPECT_EQ(pt.confirmKey, 'S');
  EXPECT_NE(pt.instructions.find("\"Eu falo ...\""), std::string::npos) << pt.instructions;
  EXPECT_NE(pt.instructions.find("Nenhuma das anteriores"), std::string::npos);
  const WindowTexts en = windowTexts(protocolWith("[texts]\noperator_language = \"en\"\n"));
  EXPECT_TRUE(looksEnglish(en.confirmAbortTitle)) << en.confirmAbortTitle;
  EXPECT_EQ(en.instructionsTitle, pt.instructionsTitle);  // the subject's stay pt-BR
  EXPECT_EQ(en.confirmKey, 'Y');
  const WindowTexts own = windowTexts(
      protocolWith("[texts]\ninstructions = \"Ouça \\\"{carrier}\\\" e escolha.\"\nbreak = \"Intervalo.\"\n"
                   "practice_wrong = \"Era {answer}.\"\nend = \"Até logo.\"\n"));
  EXPECT_EQ(own.instructions, "Ouça \"Eu falo\" e escolha.");
  EXPECT_EQ(own.breakText, "Intervalo.");
  EXPECT_EQ(fillIn(own.practiceWrong, "answer", "PAPA"), "Era PAPA.");
  EXPECT_EQ(own.end, "Até logo.");
  EXPECT_EQ(own.practiceDone, pt.practiceDone);
}

TEST(SessionTexts, AnUnknownKeyOrLanguageIsAnInputErrorNamingIt) {
  try {
    protocolWith("[texts]\nlanguage = \"fr\"\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("texts.language"), std::string::npos) << e.what();
  }
  try {
    protocolWith("[texts]\ninstruction = \"x\"\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("instruction"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fala::experiment
