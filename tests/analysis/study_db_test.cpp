// The study-database reader against the documented schema (docs/database.md,
// version 1), on databases written here with sqlite3: rows, order, undone
// answers, and the errors for files that are not fala studies.
#include <sys/stat.h>

#include <algorithm>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "fala/analysis/report.h"
#include "fala/analysis/trials.h"
#include "fala/core/error.h"
#include "fala/core/files.h"

#include "support/test_support.h"

namespace fala::analysis {
namespace {
namespace fs = std::filesystem;

// The tables analysis reads, as schema version 1 defines them (study/src/schema.cpp), written
// by hand: a database of another writer that holds only these columns is read too.
const char* kSchema = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE study (id INTEGER PRIMARY KEY CHECK (id = 1), study_id TEXT NOT NULL, protocol_hash TEXT NOT NULL,
  manifest_hash TEXT NOT NULL, created_utc TEXT NOT NULL, fala_version TEXT NOT NULL);
CREATE TABLE subjects (id INTEGER PRIMARY KEY, code TEXT NOT NULL UNIQUE, created_utc TEXT NOT NULL);
CREATE TABLE sessions (id INTEGER PRIMARY KEY, subject_id INTEGER NOT NULL, mode TEXT NOT NULL,
  status TEXT NOT NULL, started_utc TEXT NOT NULL, ended_utc TEXT, fala_version TEXT NOT NULL);
CREATE TABLE responses (id INTEGER PRIMARY KEY, subject_id INTEGER NOT NULL, session_id INTEGER NOT NULL,
  trial INTEGER NOT NULL, stimulus TEXT NOT NULL, item TEXT NOT NULL, condition TEXT NOT NULL, snr_db REAL NOT NULL,
  answer TEXT NOT NULL, correct INTEGER NOT NULL, rt_from_end_ms REAL NOT NULL, undone INTEGER NOT NULL DEFAULT 0);
INSERT INTO meta VALUES ('schema_version', '1');
INSERT INTO study VALUES (1, 'unit', 'p0', 'm0', '2026-01-01T00:00:00.000Z', 'fala test');
INSERT INTO subjects VALUES (1, 'ZED', 'x'), (2, 'ALF', 'x');
INSERT INTO sessions VALUES (1, 1, 'gui', 'completed', 'x', 'x', 'fala test'),
  (2, 2, 'gui', 'completed', 'x', 'x', 'fala test');
)sql";

void exec(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err);
  const std::string msg = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(h);
  ASSERT_EQ(rc, SQLITE_OK) << msg;
}

// Subject 1 (ZED, enrolled first) answers trials 1 and 0; subject 2 (ALF) trial 0, then
// undoes it and answers it again.
fs::path studyDb(const std::string& label, const std::string& extraSql = "") {
  const fs::path db = test::scratchDir(label) / "study.db";
  exec(db, std::string(kSchema) +
               "INSERT INTO responses(id, subject_id, session_id, trial, stimulus, item, condition, snr_db, "
               "answer, "
               "correct, rt_from_end_ms, undone) VALUES "
               "(1, 1, 1, 1, 'a.mkv', 'papa', 'audio', -12.5, 'none', 0, 800.25, 0),"
               "(2, 1, 1, 0, 'b.mkv', 'lala', 'head', 0, 'lala', 1, 612, 0),"
               "(3, 2, 2, 0, 'c.mkv', 'papa', 'audio', -12.5, 'lala', 0, 700, 1),"
               "(4, 2, 2, 0, 'c.mkv', 'papa', 'audio', -12.5, 'papa', 1, 650, 0);" +
               extraSql);
  return db;
}

std::string errorOf(const fs::path& path) {
  try {
    readTrials(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(AnalysisStudyDb, ReadsLiveAnswersInExportOrder) {
  const fs::path db = studyDb("db-read");
  const TrialSet set = readTrials(db);
  EXPECT_EQ(set.format, "study-db");
  ASSERT_TRUE(set.study);
  EXPECT_EQ(set.study->study_id, "unit");
  EXPECT_EQ(set.study->protocol_hash, "p0");
  EXPECT_EQ(set.study->schema_version, 1);
  ASSERT_EQ(set.trials.size(), 3u);  // the undone answer is not read
  // Enrolment order (ZED before ALF), then trial.
  EXPECT_EQ(set.trials[0].subject, "ZED");
  EXPECT_EQ(set.trials[0].item, "lala");
  EXPECT_TRUE(set.trials[0].correct);
  EXPECT_EQ(set.trials[1].snr_db, -12.5);
  EXPECT_EQ(set.trials[1].response, "none");
  EXPECT_EQ(*set.trials[1].rt_ms, 800.25);
  EXPECT_EQ(set.trials[2].subject, "ALF");
  EXPECT_EQ(set.trials[2].response, "papa");
  EXPECT_EQ(set.trials[2].session, "2");
  EXPECT_TRUE(set.hasResponse);
}

TEST(AnalysisStudyDb, OpensReadOnlyAndChangesNothing) {
  // As the sessions keep it: WAL mode (docs/database.md), file and folder read-only.
  const fs::path db = studyDb("db-ro", "PRAGMA journal_mode=WAL;");
  const std::string before = sha256File(db);
  ::chmod(db.c_str(), 0444);
  ::chmod(db.parent_path().c_str(), 0555);
  EXPECT_EQ(readTrials(db).trials.size(), 3u);
  ::chmod(db.parent_path().c_str(), 0755);
  ::chmod(db.c_str(), 0644);
  EXPECT_EQ(sha256File(db), before);
}

TEST(AnalysisStudyDb, FilesThatAreNotFalaStudiesAreNamed) {
  const fs::path dir = test::scratchDir("db-bad");
  test::writeText(dir / "notes.db", "subject,condition\n");
  std::string e = errorOf(dir / "notes.db");
  EXPECT_NE(e.find("notes.db"), std::string::npos) << e;
  EXPECT_NE(e.find("not an SQLite database"), std::string::npos) << e;

  exec(dir / "other.db", "CREATE TABLE t (x INTEGER);");
  e = errorOf(dir / "other.db");
  EXPECT_NE(e.find("other.db"), std::string::npos) << e;
  EXPECT_NE(e.find("not a fala study database"), std::string::npos) << e;

  exec(dir / "nometa.sqlite", "CREATE TABLE meta (key TEXT, value TEXT);");
  e = errorOf(dir / "nometa.sqlite");
  EXPECT_NE(e.find("nometa.sqlite: meta.schema_version"), std::string::npos) << e;
}

TEST(AnalysisStudyDb, AnUnknownSchemaVersionIsRefused) {
  const fs::path db = studyDb("db-v99", "UPDATE meta SET value = '99' WHERE key = 'schema_version';");
  const std::string e = errorOf(db);
  EXPECT_NE(e.find("study.db: meta.schema_version: schema version 99 is not one this fala reads"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("use a newer fala"), std::string::npos) << e;
}

TEST(AnalysisStudyDb, TextThatIsNotUtf8NamesTheRowAndTheColumn) {
  // A subject code written by another tool in Latin-1 ("José").
  const std::string e =
      errorOf(studyDb("db-utf8", "UPDATE subjects SET code = CAST(X'4A6F73E9' AS TEXT) WHERE id = 1;"));
  EXPECT_NE(e.find("study.db: subjects.code: row id "), std::string::npos) << e;
  EXPECT_NE(e.find("not valid UTF-8 (at byte 4)"), std::string::npos) << e;
}

TEST(AnalysisStudyDb, BadValuesNameTheRowAndTheColumn) {
  std::string e = errorOf(studyDb("db-val", "UPDATE responses SET correct = 2 WHERE id = 4;"));
  EXPECT_NE(e.find("study.db: responses.correct: row id 4: expected 0 or 1, got \"2\""), std::string::npos)
      << e;
  e = errorOf(studyDb("db-snr", "UPDATE responses SET snr_db = 'loud' WHERE id = 2;"));
  EXPECT_NE(e.find("responses.snr_db: row id 2"), std::string::npos) << e;
  // A column of schema version 1 missing: named with its table.
  const fs::path db = test::scratchDir("db-col") / "study.db";
  std::string schema = kSchema;
  schema.replace(schema.find("answer TEXT NOT NULL, "), 22, "");
  exec(db, schema);
  e = errorOf(db);
  EXPECT_NE(e.find("responses.answer: column missing"), std::string::npos) << e;
}

TEST(AnalysisStudyDb, ADatabaseWithoutAnswersIsAClearInputError) {
  const fs::path db = test::scratchDir("db-empty") / "study.db";
  exec(db, kSchema);
  const TrialSet set = readTrials(db);
  EXPECT_TRUE(set.trials.empty());
  try {
    runAnalysis(set, AnalysisOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("study.db: no trials"), std::string::npos) << e.what();
  }
}

// A real subject (ZED, session 1, mode "gui") and a simulated one (SIM01, session 3) in the same database:
// the simulated answers are never analysed with the real ones unless asked, and the results say so.
TEST(AnalysisStudyDb, SimulatedSessionsAreLeftOutUnlessAsked) {
  std::string sql =
      "INSERT INTO subjects VALUES (3, 'SIM01', 'x');"
      "INSERT INTO sessions VALUES (3, 3, 'simulated', 'completed', 'x', 'x', 'fala test');";
  // Both subjects answer every item × condition × SNR of a small design.
  int id = 10, trial = 100;
  for (const char* cond : {"audio", "head"})
    for (int snr : {-12, 0})
      for (const char* item : {"papa", "lala", "tata"})
        for (int subject : {1, 3}) {
          const bool right = subject == 3 || (snr == 0) != (std::string(item) == "tata");
          sql +=
              "INSERT INTO responses(id, subject_id, session_id, trial, stimulus, item, condition, snr_db, "
              "answer, "
              "correct, rt_from_end_ms) VALUES (" +
              std::to_string(id++) + ", " + std::to_string(subject) + ", " + std::to_string(subject) + ", " +
              std::to_string(trial++) + ", 'x.mkv', '" + item + "', '" + cond + "', " + std::to_string(snr) +
              ", '" + (right ? item : "none") + "', " + (right ? "1" : "0") + ", 500);";
        }
  const fs::path db = studyDb("db-sim", sql);
  const TrialSet set = readTrials(db);
  size_t simulated = 0;
  for (const Trial& t : set.trials) {
    EXPECT_EQ(t.simulated, t.subject == "SIM01") << t.subject;
    simulated += t.simulated;
  }
  ASSERT_EQ(simulated, 12u);
  AnalysisOptions o;
  o.reference = "audio";
  o.bootstrap_resamples = 20;
  o.glmm = false;
  const Analysis real = runAnalysis(set, o);
  EXPECT_FALSE(real.contains_simulated);
  EXPECT_EQ(real.simulated_trials_excluded, 12u);
  EXPECT_EQ(real.design.trials(), set.trials.size() - 12);
  EXPECT_EQ(std::count(real.design.subjects.begin(), real.design.subjects.end(), "SIM01"), 0);
  auto j = nlohmann::json::parse(resultsJson(real));
  EXPECT_EQ(j["contains_simulated"], false);
  EXPECT_EQ(j["simulated_trials_excluded"], 12);
  o.include_simulated = true;
  const Analysis all = runAnalysis(set, o);
  EXPECT_TRUE(all.contains_simulated);
  EXPECT_EQ(all.simulated_trials, 12u);
  EXPECT_EQ(all.design.trials(), set.trials.size());
  j = nlohmann::json::parse(resultsJson(all));
  EXPECT_EQ(j["contains_simulated"], true);
  EXPECT_EQ(j["simulated_trials"], 12);
}

TEST(AnalysisStudyDb, OnlySimulatedAnswersAreAnInputErrorUnlessAsked) {
  const fs::path db = studyDb("db-only-sim", "UPDATE sessions SET mode = 'simulated';");
  const TrialSet set = readTrials(db);
  AnalysisOptions o;
  o.bootstrap_resamples = 0;
  try {
    runAnalysis(set, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--include-simulated"), std::string::npos) << e.what();
  }
  o.include_simulated = true;
  o.glmm = false;
  EXPECT_TRUE(runAnalysis(set, o).contains_simulated);
}

}  // namespace
}  // namespace fala::analysis
