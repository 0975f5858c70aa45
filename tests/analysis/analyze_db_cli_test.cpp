// `fala analyze <study.db>` through the binary on a study made by
// `fala session simulate` (the experiment's own schedule, observers and store):
// the same results as its `fala session export` CSV, the protocol's audio-only
// condition as the default reference, and located errors for other databases.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "fala/core/files.h"

#include "support/reference.h"
#include "support/test_support.h"

namespace fala::analysis {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// Items with their IPA (the phonetic features need "lhalha" → ʎ, "xaxa" → ʃ, "rara" → ʁ).
const std::pair<const char*, const char*> kItems[] = {
    {"papa", "ˈpapɐ"}, {"pipi", "ˈpipɪ"}, {"tata", "ˈtatɐ"}, {"lala", "ˈlalɐ"}, {"lhalha", "ˈʎaʎɐ"},
    {"xaxa", "ˈʃaʃɐ"}, {"rara", "ˈʁaʁɐ"}, {"fufu", "ˈfufʊ"}, {"kiki", "ˈkikɪ"}};
const double kSnrs[] = {-24, -12, 0};
// The audio-only condition is not the first in byte order ("face-…" < "voice").
const std::pair<const char*, const char*> kConditions[] = {
    {"voice", "kind = \"audio-only\""},
    {"face-cdv", "kind = \"talking-head\"\nmodel = \"cdv\""},
    {"face-civ", "kind = \"talking-head\"\nmodel = \"civ\""}};

// A built stimulus set as `fala session` reads it: protocol.toml, manifest.json and
// one file per stimulus (the simulation checks their sha256 but never plays them).
fs::path writeStimulusSet(const fs::path& dir) {
  std::string toml =
      "[study]\nid = \"analyze-db-test\"\ntitle = \"Analysis of a study database\"\nseed = 11\n\n"
      "[carrier]\ntext = \"Eu falo\"\ntranscription = \"ew ˈfalʊ\"\n\n";
  for (const auto& [id, ipa] : kItems)
    toml += "[[items]]\nid = \"" + std::string(id) + "\"\northography = \"" + id + "\"\ntranscription = \"" +
            ipa + "\"\n\n";
  toml +=
      "[speech]\nsource = \"tts\"\n\n[noise]\nsnrs_db = [-24, -12, 0]\n\n"
      "[levels]\npolicy = \"fixed-speech\"\nspeech_rms_dbfs = -30\n\n";
  for (const auto& [id, keys] : kConditions)
    toml += "[[conditions]]\nid = \"" + std::string(id) + "\"\n" + keys + "\n\n";
  toml += "[session]\ninter_trial_interval_s = 0.2\n\n[output]\nnaming = \"{item}_{snr}_{condition}.mkv\"\n";
  test::writeText(dir / "protocol.toml", toml);
  json files = json::array();
  for (const auto& [item, ipa] : kItems)
    for (double snr : kSnrs)
      for (const auto& [cond, keys] : kConditions) {
        const std::string file =
            std::string(item) + "_" + std::to_string(static_cast<int>(snr)) + "_" + cond + ".mkv";
        test::writeText(dir / file, "stand-in clip " + file);
        files.push_back({{"file", file},
                         {"item", item},
                         {"condition", cond},
                         {"target_snr_db", snr},
                         {"sha256", sha256File(dir / file)}});
      }
  json manifest{{"protocol_sha256", sha256File(dir / "protocol.toml")}, {"files", files}};
  // The manifest's own hash, as `fala stimuli build` seals it (docs/stimuli.md).
  manifest["manifest_sha256"] = sha256Hex(manifest.dump());
  test::writeText(dir / "manifest.json", manifest.dump(2));
  return dir;
}

json resultsOf(const fs::path& report) {
  return json::parse(readFile(report / "results.json"));
}

struct Study {
  fs::path dir, set, db, csv;
  bool ok = false;
};

const Study& study() {
  static const Study s = [] {
    Study st;
    st.dir = test::scratchDir("analyze-db");
    st.set = writeStimulusSet(st.dir / "set");
    st.db = st.set / "simulated.db";  // simulate's default: never the real subjects' study.db
    st.csv = st.dir / "trials.csv";
    const auto sim =
        test::runFala({"session", "simulate", st.set.string(), "--subjects", "8", "--seed", "4"});
    EXPECT_EQ(sim.exitCode, 0) << sim.err;
    const auto ex = test::runFala({"session", "export", st.db.string(), "-o", st.csv.string()});
    EXPECT_EQ(ex.exitCode, 0) << ex.err;
    st.ok = sim.exitCode == 0 && ex.exitCode == 0;
    return st;
  }();
  return s;
}

TEST(AnalyzeStudyDb, DatabaseAndItsExportGiveTheSameResults) {
  const Study& s = study();
  ASSERT_TRUE(s.ok);
  const fs::path fromDb = s.dir / "report-db", fromCsv = s.dir / "report-csv";
  const auto a = test::runFala(
      {"analyze", s.db.string(), "-o", fromDb.string(), "--bootstrap", "200", "--include-simulated"});
  ASSERT_EQ(a.exitCode, 0) << a.err;
  // The CSV carries no protocol: give it the same one.
  const auto b = test::runFala({"analyze", s.csv.string(), "-o", fromCsv.string(), "--bootstrap", "200",
                                "--protocol", (s.set / "protocol.toml").string(), "--include-simulated"});
  ASSERT_EQ(b.exitCode, 0) << b.err;
  json ra = resultsOf(fromDb), rb = resultsOf(fromCsv);
  EXPECT_EQ(ra["input"]["format"], "study-db");
  EXPECT_EQ(rb["input"]["format"], "csv");
  EXPECT_EQ(ra["input"]["study"]["study_id"], "analyze-db-test");
  EXPECT_EQ(ra["input"]["protocol"]["matches_study_database"], true);
  EXPECT_EQ(ra["trials"], 8 * 9 * 3 * 3);
  // The export carries the sessions' mode: the CSV's simulated answers are known as such too.
  EXPECT_EQ(ra["contains_simulated"], true);
  EXPECT_EQ(rb["contains_simulated"], true);
  // Everything but the input's description is identical, to the byte.
  for (json* r : {&ra, &rb}) r->erase("source"), r->erase("input");
  EXPECT_EQ(ra.dump(1), rb.dump(1));
  EXPECT_EQ(readFile(fromDb / "percent_correct.csv"), readFile(fromCsv / "percent_correct.csv"));
  EXPECT_EQ(readFile(fromDb / "confusions.csv"), readFile(fromCsv / "confusions.csv"));
}

// The seeded study's results.json against the committed one
// (tests/reference/study/results.json; FALA_REGENERATE_REFERENCES=1 rewrites
// it): the schedule, the simulated observers, the store and every statistic
// end to end. Relative tolerance 1e-6: room for floating-point differences
// between compilers and libraries, none for a changed statistic (the
// simulation and the bootstrap draws are seeded); the input's
// description (paths, hashes, dates), the reference's origin (a path) and
// fala's version are left out.
TEST(AnalyzeStudyDb, TheSeededStudysResultsMatchTheCommittedOnes) {
  const Study& s = study();
  ASSERT_TRUE(s.ok);
  const fs::path out = s.dir / "report-reference";
  const auto r = test::runFala(
      {"analyze", s.db.string(), "-o", out.string(), "--bootstrap", "200", "--include-simulated"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(test::matchesReferenceJson(readFile(out / "results.json"), "study/results.json", 1e-6,
                                         {"source", "input", "fala_version", "reference_from"}));
}

TEST(AnalyzeStudyDb, ReferenceDefaultsToTheProtocolsAudioOnlyCondition) {
  const Study& s = study();
  ASSERT_TRUE(s.ok);
  const fs::path out = s.dir / "report-ref";
  const auto r = test::runFala(
      {"analyze", s.db.string(), "-o", out.string(), "--bootstrap", "50", "--include-simulated"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = resultsOf(out);
  EXPECT_EQ(j["reference"], "voice");
  EXPECT_NE(j["reference_from"].get<std::string>().find("audio-only condition of the protocol"),
            std::string::npos);
  EXPECT_EQ(j["conditions"], (json{"voice", "face-cdv", "face-civ"}));
  EXPECT_DOUBLE_EQ(j["chance"].get<double>(), 1.0 / 10.0);  // 9 items + "none of the above"
  // γ fixed for the audio-only condition only.
  for (const auto& p : j["psychometric"])
    EXPECT_EQ(p["guess_fixed"], p["condition"] == "voice") << p["condition"];
  // The protocol's phones give the features: ʎ of "lhalha" is palatal, not the [l] of its spelling.
  for (const auto& note : j["skipped"])
    EXPECT_EQ(note.get<std::string>().find("phonetic features unknown"), std::string::npos) << note;
  EXPECT_NE(r.out.find("reference voice"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "README.md"));
}

TEST(AnalyzeStudyDb, TheBareCsvNeedsItsReferenceNamedAndSaysWhatItLacks) {
  const Study& s = study();
  ASSERT_TRUE(s.ok);
  const fs::path out = s.dir / "report-bare";
  const auto r = test::runFala(
      {"analyze", s.csv.string(), "-o", out.string(), "--bootstrap", "0", "--include-simulated"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const json j = resultsOf(out);
  EXPECT_EQ(j["reference"], "face-cdv");  // the first in byte order: nothing says which is audio-only
  EXPECT_NE(j["reference_from"].get<std::string>().find("no --reference and no protocol"), std::string::npos);
  bool noted = false;
  for (const auto& note : j["skipped"])
    noted |= note.get<std::string>().find("phonetic features unknown for") != std::string::npos &&
             note.get<std::string>().find("lhalha") != std::string::npos;
  EXPECT_TRUE(noted) << j["skipped"].dump(1);
}

TEST(AnalyzeStudyDb, AnotherStudysProtocolIsRefused) {
  const Study& s = study();
  ASSERT_TRUE(s.ok);
  const fs::path other = s.dir / "other.toml";
  test::writeText(other, readFile(s.set / "protocol.toml") + "# changed\n");
  const auto r = test::runFala({"analyze", s.db.string(), "-o", (s.dir / "report-other").string(),
                                "--protocol", other.string(), "--include-simulated"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("other.toml: not the protocol of"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(s.dir / "report-other" / "results.json"));
}

void sql(const fs::path& db, const std::string& statement) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(h, statement.c_str(), nullptr, nullptr, &err);
  const std::string msg = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(h);
  ASSERT_EQ(rc, SQLITE_OK) << msg;
}

// `fala session simulate` never writes the set's default database; a real subject's answers in it are
// analysed alone, even when simulated subjects were later put into the same file on purpose (--db),
// unless --include-simulated, and then the report says so.
TEST(AnalyzeStudyDb, RealSessionsInTheDefaultDatabaseAreNeverPooledWithSimulatedOnesUnlessAsked) {
  const fs::path dir = test::scratchDir("analyze-db-real");
  const fs::path set = writeStimulusSet(dir / "set");
  auto r = test::runFala({"session", "simulate", set.string(), "--subjects", "2", "--seed", "3"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(set / "simulated.db"));
  EXPECT_FALSE(fs::exists(set / "study.db")) << "simulate wrote the real subjects' default database";
  // A real subject in study.db: the window's sessions are mode "gui" (`fala session run` needs a display,
  // so the answers come from the simulator and the session is marked as the window marks it).
  const fs::path db = set / "study.db";
  r = test::runFala({"session", "simulate", set.string(), "--db", db.string(), "--subjects", "1", "--prefix",
                     "REAL", "--seed", "8"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  sql(db, "UPDATE sessions SET mode = 'gui'");
  r = test::runFala({"session", "simulate", set.string(), "--db", db.string(), "--subjects", "2", "--prefix",
                     "SIM", "--seed", "5"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const int perSubject = 9 * 3 * 3;
  const fs::path realOnly = dir / "report-real", both = dir / "report-both";
  r = test::runFala({"analyze", db.string(), "-o", realOnly.string(), "--bootstrap", "20"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  json j = resultsOf(realOnly);
  EXPECT_EQ(j["contains_simulated"], false);
  EXPECT_EQ(j["subjects"], 1);
  EXPECT_EQ(j["trials"], perSubject);
  EXPECT_EQ(j["simulated_trials_excluded"], 2 * perSubject);
  std::string html = readFile(realOnly / "index.html");
  EXPECT_EQ(html.find("SIMULATED"), std::string::npos);
  r = test::runFala(
      {"analyze", db.string(), "-o", both.string(), "--bootstrap", "20", "--include-simulated"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  j = resultsOf(both);
  EXPECT_EQ(j["contains_simulated"], true);
  EXPECT_EQ(j["subjects"], 3);
  EXPECT_EQ(j["simulated_trials"], 2 * perSubject);
  html = readFile(both / "index.html");
  EXPECT_NE(html.find("<title>Intelligibility results — SIMULATED data</title>"), std::string::npos);
  EXPECT_NE(r.out.find("SIMULATED"), std::string::npos) << r.out;
  // Only simulated answers and no --include-simulated: an input error (exit 2), no report.
  r = test::runFala({"analyze", (set / "simulated.db").string(), "-o", (dir / "report-sim").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--include-simulated"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "report-sim" / "results.json"));
}

TEST(AnalyzeStudyDb, NonStudyDatabasesAreNamedInTheError) {
  const fs::path dir = test::scratchDir("analyze-db-bad");
  test::writeText(dir / "results.db", "not sqlite at all");
  auto r = test::runFala({"analyze", (dir / "results.db").string(), "-o", (dir / "r").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("results.db: not an SQLite database"), std::string::npos) << r.err;
  r = test::runFala({"analyze", (dir / "absent.db").string(), "-o", (dir / "r").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("absent.db: no such file"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fala::analysis
