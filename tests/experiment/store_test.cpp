#include "fala/experiment/store.h"

#include <gtest/gtest.h>

#include <sqlite3.h>

#include "fala/core/error.h"
#include "support/test_support.h"

namespace fala::experiment {
namespace {
namespace fs = std::filesystem;

std::vector<Stimulus> smallSet() {
  std::vector<Stimulus> out;
  for (const char* item : {"papa", "pipi", "pupu"})
    for (double snr : {0.0, -12.0})
      for (const char* c : {"A", "TH"})
        out.push_back({std::string(item) + "_" + std::to_string(int(snr)) + "_" + c + ".mkv", item, c, snr, "abc"});
  return out;
}

Response answer(int64_t subject, int64_t session, const ScheduledTrial& t, const std::string& a) {
  Response r;
  r.subjectId = subject;
  r.sessionId = session;
  r.trial = t.index;
  r.stimulus = t.stimulus;
  r.answer = a;
  r.correct = a == t.stimulus.item;
  r.rtFromEnd_ms = 850.5;
  r.rtFromStart_ms = 2450.5;
  r.clipStartUtc = r.clipEndUtc = r.answeredUtc = utcNow();
  return r;
}

TEST(Store, ScheduleRoundTripsAndResumeStartsAtFirstUnanswered) {
  const fs::path db = test::scratchDir("store") / "study.db";
  const Schedule schedule = makeSchedule(smallSet(), {}, 99, 0);
  int64_t subject = 0, session = 0;
  {
    Store store(db);
    store.bindStudy({"demo", "p-hash", "m-hash"});
    subject = store.subject("S01");
    store.saveSchedule(subject, schedule);
    session = store.beginSession(subject, "test");
    EXPECT_EQ(store.firstUnanswered(subject), 0);
    for (int i = 0; i < 5; ++i) store.recordResponse(answer(subject, session, schedule.trials[i], "papa"));
    EXPECT_EQ(store.firstUnanswered(subject), 5);
  }  // closed without endSession: as after a crash
  Store store(db);
  EXPECT_TRUE(store.hasSchedule(subject));
  const Schedule loaded = store.loadSchedule(subject);
  EXPECT_EQ(loaded.seed, 99u);
  ASSERT_EQ(loaded.trials.size(), schedule.trials.size());
  for (size_t i = 0; i < loaded.trials.size(); ++i) {
    EXPECT_EQ(loaded.trials[i].stimulus.file, schedule.trials[i].stimulus.file);
    EXPECT_EQ(loaded.trials[i].stimulus.snr_db, schedule.trials[i].stimulus.snr_db);
  }
  EXPECT_EQ(store.firstUnanswered(subject), 5);
  store.beginSession(subject, "test");
  EXPECT_EQ(store.countEvents("interrupted"), 1);
  EXPECT_EQ(store.trials().size(), 5u);
}

TEST(Store, NeverDuplicatesAnAnswer) {
  Store store(test::scratchDir("store") / "s.db");
  store.bindStudy({"demo", "p", "m"});
  const int64_t subject = store.subject("S02");
  const Schedule schedule = makeSchedule(smallSet(), {}, 1, 0);
  store.saveSchedule(subject, schedule);
  const int64_t session = store.beginSession(subject, "test");
  store.recordResponse(answer(subject, session, schedule.trials[0], "pipi"));
  EXPECT_THROW(store.recordResponse(answer(subject, session, schedule.trials[0], "papa")), Error);
  EXPECT_EQ(store.trials().size(), 1u);
}

TEST(Store, UndoIsRecordedAndTheTrialIsAnsweredAgain) {
  Store store(test::scratchDir("store") / "u.db");
  store.bindStudy({"demo", "p", "m"});
  const int64_t subject = store.subject("S03");
  const Schedule schedule = makeSchedule(smallSet(), {}, 2, 0);
  store.saveSchedule(subject, schedule);
  const int64_t session = store.beginSession(subject, "test");
  store.recordResponse(answer(subject, session, schedule.trials[0], "pipi"));
  store.recordResponse(answer(subject, session, schedule.trials[1], "pipi"));
  EXPECT_EQ(store.undoLast(subject, session), 1);
  EXPECT_EQ(store.countEvents("undo"), 1);
  EXPECT_EQ(store.firstUnanswered(subject), 1);
  store.recordResponse(answer(subject, session, schedule.trials[1], "papa"));
  const auto rows = store.trials();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].response.answer, "papa");
}

TEST(Store, RefusesAnotherStudysDatabase) {
  const fs::path db = test::scratchDir("store") / "x.db";
  Store(db).bindStudy({"demo", "p1", "m1"});
  Store store(db);
  try {
    store.bindStudy({"demo", "p1", "m2"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to study"), std::string::npos) << e.what();
  }
}

TEST(Store, SubjectCodesArePseudonymous) {
  Store store(test::scratchDir("store") / "c.db");
  EXPECT_THROW(store.subject("Maria da Silva"), InputError);
  EXPECT_THROW(store.subject(""), InputError);
  EXPECT_THROW(store.subject(std::string(40, 'a')), InputError);
  const int64_t a = store.subject("S-01"), b = store.subject("S_02");
  EXPECT_EQ(store.subject("S-01"), a);
  EXPECT_EQ(store.subjectOrdinal(a), 0);
  EXPECT_EQ(store.subjectOrdinal(b), 1);
}

TEST(Store, NotADatabaseOrAForeignOneIsAClearError) {
  const fs::path dir = test::scratchDir("store");
  test::writeText(dir / "notes.db", "these are my notes, not a database\n");
  try {
    Store s(dir / "notes.db");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.db"), std::string::npos);
  }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "other.db").c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  EXPECT_THROW(Store s(dir / "other.db"), InputError);
}

TEST(Store, NewerSchemaIsRefused) {
  const fs::path db = test::scratchDir("store") / "n.db";
  { Store s(db); }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "UPDATE meta SET value='99' WHERE key='schema_version'", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  try {
    Store s(db);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos);
  }
}

TEST(Store, TidyCsvHasTheDocumentedColumns) {
  Store store(test::scratchDir("store") / "e.db");
  store.bindStudy({"demo", "p", "m"});
  const int64_t subject = store.subject("S09");
  const Schedule schedule = makeSchedule(smallSet(), {}, 3, 0);
  store.saveSchedule(subject, schedule);
  const int64_t session = store.beginSession(subject, "test");
  store.recordResponse(answer(subject, session, schedule.trials[0], schedule.trials[0].stimulus.item));
  const std::string csv = trialsCsv(store.trials());
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "subject,session,trial,stimulus,item,condition,snr_db,response,correct,rt_ms,rt_from_start_ms,replays,"
            "av_offset_mean_ms,av_offset_max_ms,late_frames,dropped_frames,mode");
  EXPECT_NE(csv.find("S09,1,0," + schedule.trials[0].stimulus.file), std::string::npos) << csv;
  EXPECT_NE(csv.find(",1,850.5,2450.5,"), std::string::npos) << csv;
  EXPECT_EQ(csv.substr(csv.size() - 6), ",test\n") << csv;  // the session's mode, last
}

}  // namespace
}  // namespace fala::experiment
