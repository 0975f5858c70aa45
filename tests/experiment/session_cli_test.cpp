// `fala session` on damaged, read-only and misused databases (issue 17,
// item 7), with the README's exit codes: 2 input error, 3 environment.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "fala/core/files.h"
#include "fala/experiment/store.h"

#include "experiment/gui/synthetic_set.h"
#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;

fs::path smallSet(const fs::path& dir) {
  return test::writeSmallSyntheticSet(dir);
}

test::RunResult simulate(const fs::path& set, const fs::path& db, int subjects,
                         std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"session", "simulate", set.string(), "--subjects", std::to_string(subjects),
                                "--db",    db.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return test::runFala(args);
}

/// Runs fala as an unprivileged user when the tests run as root (for whom
/// file permissions do not apply); returns the exit code, stderr in `err`.
// The unprivileged user must reach the binary and the scratch folders: a
// checkout under a 0700 folder (mktemp -d) gives every parent o+x (traverse only).
void letOthersTraverse(fs::path p) {
  for (p = fs::absolute(p).parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
    std::error_code ec;
    const fs::perms perms = fs::status(p, ec).permissions();
    if (!ec && (perms & fs::perms::others_exec) == fs::perms::none)
      fs::permissions(p, fs::perms::others_exec, fs::perm_options::add, ec);
  }
}

int runUnprivileged(const std::vector<std::string>& args, std::string& err) {
  const fs::path errFile = test::scratchDir("unpriv") / "stderr";
  letOthersTraverse(FALA_BINARY);
  letOthersTraverse(errFile);
  for (const std::string& a : args)
    if (a.find('/') != std::string::npos) letOthersTraverse(a);
  ::chmod(errFile.parent_path().c_str(), 0777);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(126);
    const int e = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    const int o = ::open("/dev/null", O_WRONLY);
    ::dup2(e, 2);
    ::dup2(o, 1);
    std::vector<std::string> copy = args;
    std::string exe = FALA_BINARY;
    std::vector<char*> argv{exe.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::ifstream in(errFile);
  err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int64_t sessionsIn(const fs::path& db) {
  sqlite3* raw = nullptr;
  sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, "SELECT count(*) FROM sessions", -1, &st, nullptr);
  const int64_t n = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int64(st, 0) : -1;
  sqlite3_finalize(st);
  sqlite3_close(raw);
  return n;
}

TEST(SessionCli, AReadOnlyDatabaseIsAnEnvironmentError) {
  const fs::path dir = test::scratchDir("session-ro");
  const fs::path set = smallSet(dir);
  const fs::path db = dir / "study.db";
  ASSERT_EQ(simulate(set, db, 1).exitCode, 0);
  const std::string before = sha256File(db);
  ::chmod(db.c_str(), 0444);
  ::chmod(dir.c_str(), 0755);
  std::string err;
  const int code =
      runUnprivileged({"session", "simulate", set.string(), "--subjects", "2", "--db", db.string()}, err);
  ASSERT_NE(code, 126) << "cannot drop privileges";
  EXPECT_EQ(code, 3) << err;
  EXPECT_NE(err.find("study.db: the study database is read-only"), std::string::npos) << err;
  EXPECT_EQ(sha256File(db), before);
}

TEST(SessionCli, FlippedBitsAreFoundBeforeAnythingIsWritten) {
  const fs::path dir = test::scratchDir("session-flip");
  const fs::path set = smallSet(dir);
  const fs::path db = dir / "study.db";
  ASSERT_EQ(simulate(set, db, 2).exitCode, 0);
  // Flip bits in the b-tree page that holds the responses (its header and
  // cell pointers): the file still opens as SQLite.
  int64_t root = 0, pageSize = 0;
  {
    sqlite3* raw = nullptr;
    sqlite3_open(db.c_str(), &raw);
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(raw,
                       "SELECT rootpage, (SELECT page_size FROM pragma_page_size) FROM sqlite_master "
                       "WHERE name = 'responses'",
                       -1, &st, nullptr);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    root = sqlite3_column_int64(st, 0);
    pageSize = sqlite3_column_int64(st, 1);
    sqlite3_finalize(st);
    sqlite3_close(raw);
  }
  ASSERT_GT(root, 1);
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    for (int64_t off : {int64_t{3}, int64_t{4}, int64_t{9}, int64_t{12}, int64_t{13}}) {
      f.seekg((root - 1) * pageSize + off);
      char c = 0;
      f.get(c);
      f.seekp((root - 1) * pageSize + off);
      f.put(static_cast<char>(c ^ 0x5A));
    }
  }
  const std::string before = sha256File(db);
  const auto r = simulate(set, db, 3);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("study.db"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("damaged"), std::string::npos) << r.err;
  EXPECT_EQ(sha256File(db), before) << "the damaged database was written to";
}

TEST(SessionCli, ARerunAddsNoSessionForAFinishedSubject) {
  const fs::path dir = test::scratchDir("session-rerun");
  const fs::path set = smallSet(dir);
  const fs::path db = dir / "study.db";
  ASSERT_EQ(simulate(set, db, 3).exitCode, 0);
  EXPECT_EQ(sessionsIn(db), 3);
  for (int i = 0; i < 3; ++i) {
    const auto r = simulate(set, db, 3);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("0 new answer(s)"), std::string::npos) << r.out;
  }
  EXPECT_EQ(sessionsIn(db), 3);
  // A fourth subject gets its one session.
  ASSERT_EQ(simulate(set, db, 4).exitCode, 0);
  EXPECT_EQ(sessionsIn(db), 4);
}

TEST(SessionCli, AnInvalidPrefixNamesPrefixAndCreatesNoDatabase) {
  const fs::path dir = test::scratchDir("session-prefix");
  const fs::path set = smallSet(dir);
  for (const std::string& prefix : {std::string("bad prefix"), std::string("Maria/"), std::string(30, 'P')}) {
    const fs::path db = dir / "study.db";
    const auto r = simulate(set, db, 2, {"--prefix", prefix});
    EXPECT_EQ(r.exitCode, 2) << prefix << ": " << r.err;
    EXPECT_NE(r.err.find("--prefix"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("--subject:"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db)) << prefix;
  }
  // 29 letters + 3 digits is a valid 32-byte code.
  EXPECT_EQ(simulate(set, dir / "ok.db", 1, {"--prefix", std::string(29, 'P')}).exitCode, 0);
}

TEST(SessionCli, AFailedRunCreatesNoDatabase) {
  const fs::path dir = test::scratchDir("session-run-fail");
  const fs::path set = smallSet(dir);
  const fs::path db = dir / "study.db";
  // A bad subject code: an input error, before anything is opened.
  auto r =
      test::runFala({"session", "run", set.string(), "--subject", "Maria da Silva", "--db", db.string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("--subject"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(db));
  // No display: an environment error, and still no database.
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  r = test::runFala({"session", "run", set.string(), "--subject", "S01", "--db", db.string()});
  if (!saved.empty()) ::setenv("DISPLAY", saved.c_str(), 1);
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("display"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(db));
  EXPECT_FALSE(fs::exists(set / "study.db"));
}

TEST(SessionCli, ADatabaseInAMissingFolderIsAnInputError) {
  const fs::path dir = test::scratchDir("session-nodir");
  const fs::path set = smallSet(dir);
  const auto r = simulate(set, dir / "no" / "such" / "study.db", 1);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("folder does not exist"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fala::experiment
