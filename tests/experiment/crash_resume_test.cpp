// Kill -9 at random instants of simulated sessions, then resume: every
// committed answer is there exactly once, the schedule never changes, and the
// finished study equals one that was never interrupted (issue 5, "Proof").
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <random>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "fala/core/files.h"
#include "fala/experiment/store.h"

#include "experiment/gui/synthetic_set.h"
#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;

constexpr int kSubjects = 4;

// stderr goes to `errFile` when given (to show why a resume failed), else nowhere.
pid_t spawnSimulate(const fs::path& set, const fs::path& db, const fs::path& errFile = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(errFile.empty() ? devnull : ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    const std::string subjects = std::to_string(kSubjects);
    ::execl(FALA_BINARY, FALA_BINARY, "session", "simulate", set.c_str(), "--subjects", subjects.c_str(),
            "--db", db.c_str(), "--seed", "5", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// (subject, trial) → (stimulus, answer) of every live answer; fails on duplicates.
std::map<std::pair<std::string, int>, std::pair<std::string, std::string>> answers(const fs::path& db) {
  Store store(db);
  std::map<std::pair<std::string, int>, std::pair<std::string, std::string>> out;
  for (const TrialRow& row : store.trials()) {
    const auto key = std::make_pair(row.subject, row.response.trial);
    EXPECT_EQ(out.count(key), 0u) << "duplicate answer " << row.subject << " trial " << row.response.trial;
    out[key] = {row.response.stimulus.file, row.response.answer};
  }
  return out;
}

std::vector<std::string> schedules(const fs::path& db) {
  Store store(db);
  std::vector<std::string> out;
  for (int s = 1; s <= kSubjects; ++s) {
    char code[16];
    std::snprintf(code, sizeof code, "SIM%03d", s);
    const int64_t id = store.subject(code);
    if (!store.hasSchedule(id)) continue;
    std::string text;
    for (const auto& t : store.loadSchedule(id).trials) text += t.stimulus.file + ";";
    out.push_back(text);
  }
  return out;
}

TEST(CrashResume, KillNineAtRandomInstantsLosesAndDuplicatesNothing) {
  const fs::path dir = test::scratchDir("crash");
  const fs::path set = dir / "set";
  test::SyntheticSetOptions o;
  o.snrs_db = {0, -12};
  o.clip_s = 0.2;
  o.width = 32;
  o.height = 24;
  test::writeSyntheticSet(set, o);

  // The reference: the same simulation, never interrupted.
  const fs::path refDb = dir / "reference.db";
  int status = 0;
  ::waitpid(spawnSimulate(set, refDb), &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto reference = answers(refDb);
  ASSERT_EQ(reference.size(), static_cast<size_t>(kSubjects) * 12);  // 3 items × 2 SNRs × 2 conditions
  const auto refSchedules = schedules(refDb);

  // Time one full run to spread the kills over it.
  const auto t0 = std::chrono::steady_clock::now();
  ::waitpid(spawnSimulate(set, dir / "timing.db"), &status, 0);
  const double full_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();

  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> when(0.0, full_us);
  int killPoints = 0, cycles = 0;
  while (killPoints < 200) {
    const fs::path db = dir / ("crash-" + std::to_string(cycles++) + ".db");
    size_t before = 0;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const pid_t pid = spawnSimulate(set, db);
      std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(when(rng))));
      const bool killed = ::kill(pid, SIGKILL) == 0;
      ::waitpid(pid, &status, 0);
      const bool finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (WIFSIGNALED(status)) ++killPoints;
      (void)killed;
      if (!fs::exists(db)) continue;
      const auto now = answers(db);  // no duplicates (checked inside)
      ASSERT_GE(now.size(), before) << "answers lost after a kill";
      for (const auto& [key, value] : now)
        ASSERT_EQ(value, reference.at(key)) << key.first << " " << key.second;
      before = now.size();
      if (finished) break;
    }
    // Resume to the end and compare with the unbroken run.
    const fs::path errFile = dir / "resume.err";
    ::waitpid(spawnSimulate(set, db, errFile), &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "resume of " << db << ": status " << status << ", stderr: " << readFile(errFile);
    EXPECT_EQ(answers(db), reference);
    EXPECT_EQ(schedules(db), refSchedules);
  }
  EXPECT_GE(killPoints, 200);
  std::printf("crash-resume: %d kill points over %d studies, full run %.0f ms\n", killPoints, cycles,
              full_us / 1e3);
}

}  // namespace
}  // namespace fala::experiment
