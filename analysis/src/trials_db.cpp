// Reader of the fala study database (docs/database.md, schema versions 1 and 2),
// read-only with sqlite3: the same rows as `fala session export`.
#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <string>

#include "fala/analysis/trials.h"
#include "fala/core/error.h"
#include "fala/core/text.h"

namespace fala::analysis {

namespace {

// Version 2 only added the session_owners table (the live-session lock),
// which analysis does not read: both are read alike.
constexpr int kOldestSchemaVersion = 1, kNewestSchemaVersion = 2;

// The tables and columns analysis reads (the same in schema versions 1 and 2).
struct TableColumns {
  const char* table;
  std::vector<const char*> columns;
};
const TableColumns kNeeded[] = {
    {"meta", {"key", "value"}},
    {"study", {"study_id", "protocol_hash", "manifest_hash", "created_utc", "fala_version"}},
    {"subjects", {"id", "code"}},
    {"sessions", {"id", "mode"}},
    {"responses",
     {"id", "subject_id", "session_id", "trial", "item", "condition", "snr_db", "answer", "correct",
      "rt_from_end_ms", "undone"}},
};

class Db {
 public:
  explicit Db(const std::string& path) : path_(path) {
    // Read-only and never created: a missing file or a read-only folder is not changed.
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw InputError({path}, "cannot open the study database read-only: " + why);
    }
    sqlite3_busy_timeout(db_, 5000);
  }
  ~Db() { sqlite3_close(db_); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError({path_}, what + ": " + sqlite3_errmsg(db_));
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Query {
 public:
  Query(const Db& db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db.handle(), sql, -1, &stmt_, nullptr) != SQLITE_OK)
      db.fail("not a readable fala study database");
  }
  ~Query() { sqlite3_finalize(stmt_); }
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;

  Query& bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    db_.fail("reading the study database failed");
  }
  int type(int col) const { return sqlite3_column_type(stmt_, col); }
  std::string text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
  }
  int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }

 private:
  const Db& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

int checkSchema(const Db& db) {
  std::set<std::string> tables;
  {
    Query q(db, "SELECT name FROM sqlite_master WHERE type = 'table'");
    while (q.step()) tables.insert(q.text(0));
  }
  if (!tables.count("meta"))
    throw InputError({db.path()}, tables.empty() ? "an empty SQLite database, not a fala study database"
                                                 : "an SQLite database, but not a fala study database "
                                                   "(no meta table; see docs/database.md)");
  Query v(db, "SELECT value FROM meta WHERE key = 'schema_version'");
  if (!v.step())
    throw InputError({db.path(), 0, "meta.schema_version"}, "missing: not a fala study database");
  const std::string text = v.text(0);
  int version = 0;
  if (std::sscanf(text.c_str(), "%d", &version) != 1 || std::to_string(version) != text)
    throw InputError({db.path(), 0, "meta.schema_version"}, "expected an integer, got \"" + text + "\"");
  if (version < kOldestSchemaVersion || version > kNewestSchemaVersion)
    throw InputError({db.path(), 0, "meta.schema_version"},
                     "schema version " + text + " is not one this fala's analysis reads (versions " +
                         std::to_string(kOldestSchemaVersion) + " to " +
                         std::to_string(kNewestSchemaVersion) + ")" +
                         (version > kNewestSchemaVersion ? ": use a newer fala" : ""));
  for (const TableColumns& t : kNeeded) {
    if (!tables.count(t.table))
      throw InputError({db.path(), 0, t.table},
                       "table missing from a fala study database of schema version " + text);
    std::set<std::string> columns;
    Query q(db, ("SELECT name FROM pragma_table_info('" + std::string(t.table) + "')").c_str());
    while (q.step()) columns.insert(q.text(0));
    for (const char* c : t.columns)
      if (!columns.count(c))
        throw InputError({db.path(), 0, std::string(t.table) + "." + c},
                         "column missing from a fala study database of schema version " + text);
  }
  return version;
}

StudyRecord readStudy(const Db& db, int schemaVersion) {
  StudyRecord s;
  s.schema_version = schemaVersion;
  Query q(db, "SELECT study_id, protocol_hash, manifest_hash, created_utc, fala_version FROM study");
  if (!q.step())
    throw InputError({db.path(), 0, "study"},
                     "no study row: the database was created but no session ever started");
  s.study_id = q.text(0), s.protocol_hash = q.text(1), s.manifest_hash = q.text(2);
  s.created_utc = q.text(3), s.fala_version = q.text(4);
  return s;
}

// Values are checked as the CSV reader checks fields: the location is the
// responses row (its id) and the column.
struct RowChecker {
  const Db& db;
  int64_t id;
  SourceLocation at(const char* column) const { return {db.path(), 0, column}; }
  std::string row() const { return "row id " + std::to_string(id) + ": "; }
  std::string text(const Query& q, int col, const char* column) const {
    if (q.type(col) != SQLITE_TEXT || q.text(col).empty())
      throw InputError(at(column), row() + "expected a non-empty text value");
    std::string value = q.text(col);
    size_t offset = 0;
    if (!fala::text::decodeUtf8(value, &offset))
      throw InputError(at(column), row() + "not valid UTF-8 (at byte " + std::to_string(offset + 1) + ")");
    return value;
  }
};

}  // namespace

bool isSqliteFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof head);
  return in.gcount() == 16 && std::memcmp(head, "SQLite format 3\0", 16) == 0;
}

TrialSet readStudyDatabase(const std::filesystem::path& path) {
  const Db db(path.string());
  const int schemaVersion = checkSchema(db);
  TrialSet set;
  set.source = path.string();
  set.format = "study-db";
  set.study = readStudy(db, schemaVersion);
  // The rows and order of Store::trials() / `fala session export`.
  Query q(db,
          "SELECT r.id, s.code, r.session_id, r.item, r.condition, r.snr_db, r.answer, r.correct, "
          "r.rt_from_end_ms, e.mode FROM responses r JOIN subjects s ON s.id = r.subject_id "
          "LEFT JOIN sessions e ON e.id = r.session_id WHERE r.undone = 0 ORDER BY s.id, r.trial");
  bool allResponses = true;
  while (q.step()) {
    const RowChecker c{db, q.integer(0)};
    Trial t;
    t.subject = c.text(q, 1, "subjects.code");
    if (q.type(2) != SQLITE_INTEGER)
      throw InputError(c.at("responses.session_id"), c.row() + "expected an integer");
    t.session = std::to_string(q.integer(2));
    t.item = c.text(q, 3, "responses.item");
    t.condition = c.text(q, 4, "responses.condition");
    if ((q.type(5) != SQLITE_FLOAT && q.type(5) != SQLITE_INTEGER) || !std::isfinite(q.real(5)))
      throw InputError(c.at("responses.snr_db"),
                       c.row() + "expected an SNR in dB (a number), got \"" + q.text(5) + "\"");
    t.snr_db = q.real(5);
    t.response = c.text(q, 6, "responses.answer");
    if (q.type(7) != SQLITE_INTEGER || (q.integer(7) != 0 && q.integer(7) != 1))
      throw InputError(c.at("responses.correct"), c.row() + "expected 0 or 1, got \"" + q.text(7) + "\"");
    t.correct = q.integer(7) == 1;
    if (q.type(8) == SQLITE_FLOAT || q.type(8) == SQLITE_INTEGER) t.rt_ms = q.real(8);
    if (q.type(9) != SQLITE_TEXT)
      throw InputError(c.at("responses.session_id"), c.row() + "no session " + t.session +
                                                         " in the sessions table (its mode says whether "
                                                         "the answers are a subject's or simulated)");
    t.simulated = q.text(9) == "simulated";
    allResponses = allResponses && !t.response.empty();
    set.trials.push_back(std::move(t));
  }
  set.hasResponse = allResponses && !set.trials.empty();
  return set;
}

}  // namespace fala::analysis
