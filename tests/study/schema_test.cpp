// The study data layer (fala/study): the schema written once, read back from
// its own SQL; the check every reader runs; the SQLite wrapper's errors.
#include "fala/study/schema.h"

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/study/sqlite.h"

#include "support/test_support.h"

namespace fala::study {
namespace {
namespace fs = std::filesystem;

bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// A database of `version` made with the schema's own SQL.
fs::path database(const std::string& label, int version, const std::string& extraSql = "") {
  const fs::path path = test::scratchDir(label) / "study.db";
  const Connection db(path.string(), Connection::Mode::ReadWriteCreate);
  for (int v = 1; v <= version; ++v) db.exec(std::string(schemaSql(v)).c_str());
  db.exec(
      ("INSERT INTO meta VALUES ('schema_version', '" + std::to_string(version) + "');" + extraSql).c_str());
  return path;
}

std::string inputErrorOf(const fs::path& path, const std::vector<TableColumns>& needed) {
  try {
    const Connection db(path.string(), Connection::Mode::ReadOnly);
    checkStudySchema(db, needed);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return {};
}

TEST(StudySchema, ColumnsComeFromTheSchemaSql) {
  const std::vector<std::string> responses = schemaColumns("responses");
  for (const char* c : {"id", "subject_id", "session_id", "trial", "stimulus", "item", "condition", "snr_db",
                        "answer", "correct", "rt_from_end_ms", "frame_log", "undone"})
    EXPECT_TRUE(has(responses, c)) << c;
  EXPECT_EQ(responses.front(), "id");
  EXPECT_TRUE(has(schemaColumns("session_owners"), "heartbeat_ms"));  // what version 2 added
  EXPECT_TRUE(schemaColumns("no_such_table").empty());
  EXPECT_TRUE(schemaSql(kSchemaVersion + 1).empty());
  EXPECT_NE(schemaSql(2).find("CREATE TABLE session_owners"), std::string_view::npos);
  EXPECT_EQ(schemaSql(1).find("session_owners"), std::string_view::npos);
}

TEST(StudySchema, EveryReadableVersionPassesTheCheck) {
  const std::vector<TableColumns> needed = {{"responses", {"item", "answer", "undone"}},
                                            {"subjects", {"code"}}};
  for (int version = kOldestSchemaVersion; version <= kSchemaVersion; ++version) {
    const fs::path path = database("study-v" + std::to_string(version), version);
    const Connection db(path.string(), Connection::Mode::ReadOnly);
    EXPECT_EQ(checkStudySchema(db, needed), version);
  }
}

TEST(StudySchema, WhatIsNotAStudyOfAReadableVersionIsAnInputErrorNamingIt) {
  const fs::path newer = database("study-newer", kSchemaVersion);
  {
    const Connection db(newer.string(), Connection::Mode::ReadWriteCreate);
    db.exec("UPDATE meta SET value = '9' WHERE key = 'schema_version'");
  }
  std::string e = inputErrorOf(newer, {});
  EXPECT_NE(
      e.find("study.db: meta.schema_version: schema version 9 is not one this fala reads (versions 1 to 3)"
             ": use a newer fala"),
      std::string::npos)
      << e;
  const fs::path other = test::scratchDir("study-foreign") / "notes.db";
  Connection(other.string(), Connection::Mode::ReadWriteCreate).exec("CREATE TABLE notes (t TEXT)");
  e = inputErrorOf(other, {});
  EXPECT_NE(e.find("not a fala study database (no meta table"), std::string::npos) << e;
  const fs::path dropped = database("study-dropped", 2, "ALTER TABLE responses DROP COLUMN replays;");
  e = inputErrorOf(dropped, {{"responses", {"item", "replays"}}});
  EXPECT_NE(
      e.find("study.db: responses.replays: column missing from a fala study database of schema version 2"),
      std::string::npos)
      << e;
}

TEST(StudySchema, AReaderAskingForAColumnTheSchemaLacksIsAnInternalError) {
  const fs::path path = database("study-reader", 2);
  const Connection db(path.string(), Connection::Mode::ReadOnly);
  EXPECT_THROW(checkStudySchema(db, {{"responses", {"answr"}}}), InternalError);
}

TEST(StudySqlite, ReadOnlyNeverCreatesAndErrorsKeepTheCode) {
  const fs::path missing = test::scratchDir("study-ro") / "absent.db";
  try {
    Connection db(missing.string(), Connection::Mode::ReadOnly);
    FAIL() << "opened a missing file read-only";
  } catch (const SqliteError& e) {
    EXPECT_EQ(e.code(), SQLITE_CANTOPEN) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing));
  const fs::path path = database("study-stmt", 2);
  const Connection db(path.string(), Connection::Mode::ReadOnly);
  try {
    Statement(db, "INSERT INTO meta VALUES ('x', 'y')").run();
    FAIL() << "wrote through a read-only connection";
  } catch (const SqliteError& e) {
    EXPECT_EQ(e.code(), SQLITE_READONLY) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string() + ": SQLite step failed"), std::string::npos)
        << e.what();
  }
  Statement q(db, "SELECT value FROM meta WHERE key = ?");
  q.bind(1, std::string("schema_version"));
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.type(0), SQLITE_TEXT);
  EXPECT_EQ(q.text(0), "2");
  EXPECT_FALSE(q.step());
}

}  // namespace
}  // namespace fala::study
