// Several stations (issue 15, part 6): `fala session merge a.db b.db … -o
// study.db` and `fala analyze a.db b.db …` against one database that holds
// the same sessions, and the merge's refusals (another protocol, a file that
// is not a database, a truncated one, a subject in two stations, an existing
// output), each naming the file(s) with exit code 2 and leaving no output.
#include <sys/stat.h>
#include <unistd.h>

#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "fala/core/files.h"

#include "experiment/gui/synthetic_set.h"
#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

int64_t scalar(const fs::path& db, const std::string& sql) {
  sqlite3* raw = nullptr;
  sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, sql.c_str(), -1, &st, nullptr);
  const int64_t n = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int64(st, 0) : -1;
  sqlite3_finalize(st);
  sqlite3_close(raw);
  return n;
}

test::RunResult simulate(const fs::path& set, const fs::path& db, const std::string& prefix) {
  return test::runFala({"session", "simulate", set.string(), "--subjects", "2", "--seed", "5", "--prefix",
                        prefix, "--db", db.string()});
}

struct Stations {
  fs::path dir, set, all;
  std::vector<fs::path> dbs;  // one per station
  bool ok = false;
};

// Three stations with two simulated subjects each, and one database into
// which the same three simulations ran one after the other.
const Stations& stations() {
  static const Stations s = [] {
    Stations st;
    st.dir = test::scratchDir("stations");
    test::SyntheticSetOptions o;
    o.snrs_db = {0, -12, -24};
    o.clip_s = 0.2;
    o.width = 32;
    o.height = 24;
    test::writeSyntheticSet(st.dir / "set", o);
    st.set = st.dir / "set";
    st.all = st.dir / "all.db";
    st.ok = true;
    for (const char* prefix : {"A", "B", "C"}) {
      st.dbs.push_back(st.dir / (std::string("station-") + prefix + ".db"));
      const auto r = simulate(st.set, st.dbs.back(), prefix);
      const auto a = simulate(st.set, st.all, prefix);
      EXPECT_EQ(r.exitCode, 0) << r.err;
      EXPECT_EQ(a.exitCode, 0) << a.err;
      st.ok = st.ok && r.exitCode == 0 && a.exitCode == 0;
    }
    return st;
  }();
  return s;
}

std::vector<std::string> mergeArgs(const std::vector<fs::path>& dbs, const fs::path& out) {
  std::vector<std::string> args{"session", "merge"};
  for (const fs::path& d : dbs) args.push_back(d.string());
  args.insert(args.end(), {"-o", out.string()});
  return args;
}

json analysisOf(const std::vector<fs::path>& dbs, const fs::path& report) {
  std::vector<std::string> args{"analyze"};
  for (const fs::path& d : dbs) args.push_back(d.string());
  args.insert(args.end(), {"-o", report.string(), "--bootstrap", "100", "--include-simulated"});
  const auto r = test::runFala(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  json j = json::parse(readFile(report / "results.json"));
  j.erase("source");  // the input's description (paths, hashes) is all that may differ
  j.erase("input");
  return j;
}

TEST(StationsMerge, ThreeStationsMergeIntoWhatOneDatabaseHoldingThemAllGives) {
  const Stations& s = stations();
  ASSERT_TRUE(s.ok);
  const fs::path merged = s.dir / "merged.db";
  const auto m = test::runFala(mergeArgs(s.dbs, merged));
  ASSERT_EQ(m.exitCode, 0) << m.err;
  EXPECT_NE(m.out.find("6 subject(s), 108 answer(s)"), std::string::npos) << m.out;  // 6 × 18 trials
  // Every answer exactly once: as many rows as the stations hold together, one per (subject, trial).
  int64_t stationRows = 0;
  for (const fs::path& db : s.dbs) stationRows += scalar(db, "SELECT count(*) FROM responses");
  EXPECT_EQ(scalar(merged, "SELECT count(*) FROM responses"), stationRows);
  EXPECT_EQ(scalar(merged, "SELECT count(DISTINCT subject_id || '/' || trial) FROM responses"), stationRows);
  EXPECT_EQ(scalar(merged, "SELECT count(*) FROM subjects"), 6);
  EXPECT_EQ(scalar(merged, "SELECT count(*) FROM schedule_trials"), 6 * 18);
  EXPECT_EQ(scalar(merged, "SELECT count(*) FROM meta WHERE key = 'merged_from'"), 1);
  // No response points at a subject or session of another station.
  EXPECT_EQ(scalar(merged,
                   "SELECT count(*) FROM responses r JOIN sessions e ON e.id = r.session_id "
                   "WHERE e.subject_id != r.subject_id"),
            0);
  // The trial table is the one of the single database, byte for byte.
  const fs::path csvMerged = s.dir / "merged.csv", csvAll = s.dir / "all.csv";
  ASSERT_EQ(test::runFala({"session", "export", merged.string(), "-o", csvMerged.string()}).exitCode, 0);
  ASSERT_EQ(test::runFala({"session", "export", s.all.string(), "-o", csvAll.string()}).exitCode, 0);
  EXPECT_EQ(readFile(csvMerged), readFile(csvAll));
  // The analyses are identical: of the merged file, of the three stations merged in memory, of one database.
  const json ofAll = analysisOf({s.all}, s.dir / "report-all");
  EXPECT_EQ(ofAll["trials"], 108);
  EXPECT_EQ(analysisOf({merged}, s.dir / "report-merged").dump(1), ofAll.dump(1));
  EXPECT_EQ(analysisOf(s.dbs, s.dir / "report-stations").dump(1), ofAll.dump(1));
  // A merged database is a study database like any other: a session resumes on it.
  const auto more = simulate(s.set, merged, "D");
  EXPECT_EQ(more.exitCode, 0) << more.err;
  EXPECT_EQ(scalar(merged, "SELECT count(*) FROM responses"), stationRows + 2 * 18);
}

TEST(StationsMerge, AnotherProtocolIsRefusedNamingBothFilesAndWhatDiffers) {
  const Stations& s = stations();
  ASSERT_TRUE(s.ok);
  const fs::path other = s.dir / "other";
  test::SyntheticSetOptions o;
  o.snrs_db = {0};
  o.clip_s = 0.2;
  o.width = 32;
  o.height = 24;
  o.sessionToml = "inter_trial_interval_s = 0.5\n";  // another protocol file, another hash
  test::writeSyntheticSet(other / "set", o);
  const fs::path otherDb = other / "x.db";
  ASSERT_EQ(simulate(other / "set", otherDb, "X").exitCode, 0);
  const fs::path out = s.dir / "mixed.db";
  const auto r = test::runFala(mergeArgs({s.dbs[0], otherDb}, out));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(s.dbs[0].string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(otherDb.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("protocol hash"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // fala analyze merges in memory with the same check.
  const auto a =
      test::runFala({"analyze", s.dbs[0].string(), otherDb.string(), "-o", (s.dir / "rx").string()});
  EXPECT_EQ(a.exitCode, 2) << a.err;
  EXPECT_NE(a.err.find("protocol hash"), std::string::npos) << a.err;
}

TEST(StationsMerge, AFileThatIsNotADatabaseOrATruncatedOneIsNamed) {
  const Stations& s = stations();
  ASSERT_TRUE(s.ok);
  const fs::path text = s.dir / "notes.db";
  test::writeText(text, "subject,condition\nA001,audio\n");
  const fs::path out = s.dir / "bad.db";
  auto r = test::runFala(mergeArgs({s.dbs[0], text}, out));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(text.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not an SQLite database"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A copy cut short (an interrupted transfer from a station).
  const fs::path cut = s.dir / "cut.db";
  fs::copy_file(s.dbs[1], cut);
  const auto size = fs::file_size(cut);
  ASSERT_GT(size, 8192u);
  fs::resize_file(cut, size / 2);
  r = test::runFala(mergeArgs({s.dbs[0], cut}, out));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(cut.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // Nothing of the failed merges is left in the folder (no temporary).
  for (const auto& e : fs::directory_iterator(s.dir))
    EXPECT_EQ(e.path().filename().string().find("bad.db"), std::string::npos) << e.path();
}

TEST(StationsMerge, ASubjectInTwoStationsTheSameFileTwiceAndAnExistingOutputAreRefused) {
  const Stations& s = stations();
  ASSERT_TRUE(s.ok);
  const fs::path out = s.dir / "dup.db";
  // all.db holds station A's subjects too.
  auto r = test::runFala(mergeArgs({s.dbs[0], s.all}, out));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("subject A001"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(s.dbs[0].string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(s.all.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = test::runFala(mergeArgs({s.dbs[0], s.dbs[0]}, out));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
  // An existing output is kept unless --force.
  test::writeText(out, "keep me");
  r = test::runFala(mergeArgs({s.dbs[0], s.dbs[1]}, out));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(readFile(out), "keep me");
  std::vector<std::string> args = mergeArgs({s.dbs[0], s.dbs[1]}, out);
  args.push_back("--force");
  r = test::runFala(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(scalar(out, "SELECT count(*) FROM subjects"), 4);
  // The output can never be one of the inputs.
  args = mergeArgs({s.dbs[0], s.dbs[1]}, s.dbs[1]);
  args.push_back("--force");
  r = test::runFala(args);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("one of the inputs"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fala::experiment
