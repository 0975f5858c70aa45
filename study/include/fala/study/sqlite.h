// One RAII wrapper over the SQLite C API for every reader and writer of a
// study database (experiment's Store, analysis), with errors that name the
// database and keep SQLite's result code.
#pragma once

#include <cstdint>
#include <string>

#include <sqlite3.h>

#include "fala/core/error.h"

namespace fala::study {

/// An SQLite call failed; `code` is its primary result code (SQLITE_CORRUPT,
/// SQLITE_READONLY …), so callers can tell a damaged file from a failing system.
class SqliteError : public SystemError {
 public:
  SqliteError(const std::string& what, int code) : SystemError(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

/// One connection, closed when destroyed.
class Connection {
 public:
  enum class Mode {
    ReadOnly,         ///< never creates nor changes the file
    ReadWriteCreate,  ///< serialized (SQLITE_OPEN_FULLMUTEX): the store's background threads share none of it
  };
  /// Throws SqliteError (the code of the failed open) when SQLite cannot open it.
  Connection(const std::string& path, Mode mode, int busyTimeout_ms = 5000);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  /// Runs SQL without results (several statements allowed); SqliteError on failure.
  void exec(const char* sql) const;
  /// Closes now (the destructor does nothing more); for a caller that must
  /// close before it reports an error.
  void close();

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& dbPath);
  Statement(const Connection& db, const char* sql) : Statement(db.handle(), sql, db.path()) {}
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, int64_t v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
  Statement& bind(int i, int v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
  Statement& bind(int i, double v) { return check(sqlite3_bind_double(stmt_, i, v)); }
  Statement& bind(int i, const std::string& v) {
    return check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  Statement& bindNull(int i) { return check(sqlite3_bind_null(stmt_, i)); }
  /// Binds column `col` of the current row of `from` as it is (its type and value).
  Statement& bindColumn(int i, const Statement& from, int col) {
    return check(sqlite3_bind_value(stmt_, i, sqlite3_column_value(from.stmt_, col)));
  }

  /// true while a row is available.
  bool step();
  void run() {
    while (step()) {
    }
  }
  /// Ready to bind and run again.
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  int type(int col) const { return sqlite3_column_type(stmt_, col); }  ///< SQLITE_INTEGER, SQLITE_TEXT …
  bool isNull(int col) const { return type(col) == SQLITE_NULL; }
  int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::string text(int col) const;

 private:
  Statement& check(int rc) {
    if (rc != SQLITE_OK) fail("bind");
    return *this;
  }
  [[noreturn]] void fail(const char* what) const;

  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string path_;
};

}  // namespace fala::study
