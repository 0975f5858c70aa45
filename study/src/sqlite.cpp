#include "fala/study/sqlite.h"

namespace fala::study {

Connection::Connection(const std::string& path, Mode mode, int busyTimeout_ms) : path_(path) {
  const int flags = mode == Mode::ReadOnly
                        ? SQLITE_OPEN_READONLY
                        : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    const int code = db_ ? sqlite3_errcode(db_) & 0xff : SQLITE_NOMEM;
    sqlite3_close(db_);
    db_ = nullptr;
    throw SqliteError(why, code);
  }
  sqlite3_busy_timeout(db_, busyTimeout_ms);
}

Connection::~Connection() {
  close();
}

void Connection::close() {
  sqlite3_close(db_);
  db_ = nullptr;
}

void Connection::exec(const char* sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw SqliteError(path_ + ": " + msg, sqlite3_errcode(db_) & 0xff);
  }
}

Statement::Statement(sqlite3* db, const char* sql, const std::string& dbPath) : db_(db), path_(dbPath) {
  if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail("step");
}

std::string Statement::text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         static_cast<size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string();
}

void Statement::fail(const char* what) const {
  throw SqliteError(path_ + ": SQLite " + what + " failed: " + sqlite3_errmsg(db_),
                    sqlite3_errcode(db_) & 0xff);
}

}  // namespace fala::study
