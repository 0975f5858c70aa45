// Two live sessions for one subject (issue 17, item 4): a session held by a
// live process (a forked child running a real Session) refuses a second
// `fala session simulate` on the same database and subject; once the holder
// is killed with SIGKILL, the next run takes its session over as crashed and
// finishes the subject with every answer once.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>

#include <gtest/gtest.h>

#include "fala/experiment/session.h"
#include "fala/experiment/store.h"
#include "fala/experiment/study_loader.h"

#include "experiment/gui/synthetic_set.h"
#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;

fs::path smallSet(const fs::path& dir) {
  return test::writeSmallSyntheticSet(dir);
}

/// A child process that opens a session for `subject`, answers `answers`
/// trials, tells the parent through a pipe, then waits to be killed.
class SessionHolder {
 public:
  SessionHolder(const fs::path& set, const fs::path& db, const std::string& subject, int answers) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(fds[0]);
      char status = 'E';
      try {
        const StimulusSetInfo info = openStimulusSet(set);
        Store store(db);
        Session session(store, info.spec, subject, "holder");
        for (int i = 0; i < answers; ++i) {
          Response r;
          r.answer = session.current().stimulus.item;
          session.answer(r);
        }
        status = 'R';
        (void)!::write(fds[1], &status, 1);
        for (;;) ::pause();
      } catch (...) {
      }
      (void)!::write(fds[1], &status, 1);
      ::_exit(1);
    }
    ::close(fds[1]);
    char status = 0;
    ready_ = ::read(fds[0], &status, 1) == 1 && status == 'R';
    ::close(fds[0]);
  }
  ~SessionHolder() { killNine(); }
  bool ready() const { return ready_; }
  pid_t pid() const { return pid_; }
  void killNine() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  bool ready_ = false;
};

struct DbCounts {
  size_t answers = 0;
  std::set<std::pair<std::string, int>> keys;
  int interrupted = 0;
};

DbCounts counts(const fs::path& db) {
  Store store(db);
  DbCounts c;
  for (const TrialRow& row : store.trials()) {
    ++c.answers;
    EXPECT_TRUE(c.keys.insert({row.subject, row.response.trial}).second)
        << "duplicate answer " << row.subject << " trial " << row.response.trial;
  }
  c.interrupted = store.countEvents("interrupted");
  return c;
}

TEST(LiveSession, ASecondSimulateIsRefusedWhileTheFirstLivesAndTakesOverAfterKillNine) {
  const fs::path dir = test::scratchDir("live-session");
  const fs::path set = smallSet(dir);
  const fs::path db = dir / "study.db";
  SessionHolder holder(set, db, "SIM001", 5);
  ASSERT_TRUE(holder.ready());

  // The same subject: refused, an environment condition (exit 3), naming the holder.
  auto r = test::runFala({"session", "simulate", set.string(), "--subjects", "2", "--db", db.string()});
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("subject SIM001 is in a live session"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pid " + std::to_string(holder.pid())), std::string::npos) << r.err;
  DbCounts c = counts(db);
  EXPECT_EQ(c.answers, 5u);  // the second run wrote no answer
  EXPECT_EQ(c.interrupted, 0);

  // Other subjects run beside it.
  r = test::runFala(
      {"session", "simulate", set.string(), "--subjects", "2", "--db", db.string(), "--prefix", "OTHER"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(counts(db).answers, 5u + 2 * 12);

  // The holder dies without closing; the next run takes SIM001 over.
  holder.killNine();
  r = test::runFala({"session", "simulate", set.string(), "--subjects", "2", "--db", db.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  c = counts(db);
  EXPECT_EQ(c.answers, 4u * 12);  // SIM001, SIM002, OTHER001, OTHER002: 12 trials each, once
  EXPECT_EQ(c.interrupted, 1);
  Store store(db);
  EXPECT_EQ(store.countSessions(store.subject("SIM001")), 2);  // the holder's (interrupted) and the takeover
}

TEST(LiveSession, TwoStartsOfANewSubjectAtOnceMakeOneSchedule) {
  // Two processes racing for a subject nobody has run: one wins the session
  // (and makes the schedule), the other is refused or finds it finished.
  const fs::path dir = test::scratchDir("live-race");
  const fs::path set = smallSet(dir);
  const fs::path db = dir / "study.db";
  { Store init(db); }  // the schema exists, so both start from the same file
  std::vector<pid_t> pids;
  for (int i = 0; i < 2; ++i) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const std::string d = db.string(), s = set.string();
      ::freopen("/dev/null", "w", stdout);
      ::freopen("/dev/null", "w", stderr);
      ::execl(FALA_BINARY, FALA_BINARY, "session", "simulate", s.c_str(), "--subjects", "1", "--db",
              d.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    pids.push_back(pid);
  }
  std::vector<int> codes;
  for (pid_t pid : pids) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    codes.push_back(WEXITSTATUS(status));
  }
  for (int code : codes) EXPECT_TRUE(code == 0 || code == 3) << code;
  EXPECT_NE(codes[0] + codes[1], 6) << "one of them must have run";
  const DbCounts c = counts(db);
  EXPECT_EQ(c.answers, 12u);
}

}  // namespace
}  // namespace fala::experiment
