#include "fala/study/merge.h"

#include <algorithm>
#include <cstdint>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/version.h"
#include "fala/study/schema.h"

namespace fala::study {
namespace {
namespace fs = std::filesystem;

// What every input must hold to be merged (the tables that carry ids).
const std::vector<TableColumns> kNeeded = {
    {"meta", {"key", "value"}},
    {"study", {"study_id", "protocol_hash", "manifest_hash"}},
    {"subjects", {"id", "code"}},
    {"sessions", {"id", "subject_id"}},
    {"responses", {"id", "subject_id", "session_id", "trial", "undone"}},
    {"events", {"id", "session_id"}},
};

// Never copied row by row: meta and study are the output's own (the study row
// comes from the first input); session_owners names live processes.
bool copiedTable(const std::string& table) {
  return table != "meta" && table != "study" && table != "session_owners" && table.rfind("sqlite_", 0) != 0;
}

struct Input {
  fs::path path;
  std::unique_ptr<Connection> db;
  int version = 0;
  std::string studyId, protocolHash, manifestHash;
};

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

uint32_t bigEndian(const unsigned char* p, int bytes) {
  uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

// The SQLite file header (sqlite.org/fileformat.html, §1.3): the magic string,
// the page size at offset 16, and the database size in pages at offset 28,
// valid when the "version-valid-for" number (92) equals the change counter (24).
void checkHeader(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[100] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  const std::streamsize got = in.gcount();
  static const char kMagic[] = "SQLite format 3";
  if (got < 16 || !std::equal(kMagic, kMagic + 16, head))
    throw InputError({path.string()}, got == 0 ? "an empty file, not a fala study database"
                                               : "not an SQLite database (no SQLite header): not a fala "
                                                 "study database");
  if (got < 100)
    throw InputError({path.string()}, "truncated: " + std::to_string(got) +
                                          " bytes, shorter than an SQLite header (100 bytes)");
  uint64_t pageSize = bigEndian(head + 16, 2);
  if (pageSize == 1) pageSize = 65536;
  const uint64_t pages = bigEndian(head + 28, 4);
  const bool sizeValid = bigEndian(head + 92, 4) == bigEndian(head + 24, 4);
  std::error_code ec;
  const uint64_t bytes = fs::file_size(path, ec);
  if (!ec && sizeValid && pages > 0 && bytes < pages * pageSize)
    throw InputError({path.string()}, "truncated: its header says " + std::to_string(pages) + " pages of " +
                                          std::to_string(pageSize) + " bytes (" +
                                          std::to_string(pages * pageSize) + " bytes), the file has " +
                                          std::to_string(bytes) +
                                          " (an interrupted copy?): copy it again from its station");
}

Input openInput(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError({path.string()}, "no such study database");
  if (!fs::is_regular_file(path, ec)) throw InputError({path.string()}, "not a file");
  checkHeader(path);
  Input in;
  in.path = path;
  try {
    in.db = std::make_unique<Connection>(path.string(), Connection::Mode::ReadOnly);
    std::vector<std::string> problems;
    Statement check(*in.db, "PRAGMA quick_check(10)");
    while (check.step())
      if (check.text(0) != "ok") problems.push_back(check.text(0).substr(0, 200));
    if (!problems.empty()) {
      std::string list;
      for (const std::string& p : problems) list += "\n  " + p;
      throw InputError({path.string()}, "the study database is damaged (SQLite quick_check found:" + list +
                                            "\n): copy it again from its station, or recover it "
                                            "(sqlite3 <copy> .recover)");
    }
    in.version = checkStudySchema(*in.db, kNeeded);
    Statement q(*in.db, "SELECT study_id, protocol_hash, manifest_hash FROM study WHERE id = 1");
    if (!q.step())
      throw InputError({path.string(), 0, "study"},
                       "no study row: the database was created but no session ever started");
    in.studyId = q.text(0);
    in.protocolHash = q.text(1);
    in.manifestHash = q.text(2);
  } catch (const SqliteError& e) {
    throw InputError({path.string()}, std::string("not a readable fala study database: ") + e.what());
  }
  return in;
}

void checkSameStudy(const Input& first, const Input& other) {
  auto differ = [&](const char* what, const std::string& a, const std::string& b) {
    throw InputError({other.path.string()},
                     "not the same study as " + first.path.string() + ": " + what + " " + b.substr(0, 16) +
                         " here, " + a.substr(0, 16) + " in " + first.path.string() +
                         " (stations merged into one study must run the same protocol on the same "
                         "stimulus set)");
  };
  if (first.studyId != other.studyId) differ("study id", first.studyId, other.studyId);
  if (first.protocolHash != other.protocolHash)
    differ("protocol hash", first.protocolHash, other.protocolHash);
  if (first.manifestHash != other.manifestHash)
    differ("manifest hash", first.manifestHash, other.manifestHash);
}

std::vector<std::string> columnsOf(const Connection& db, const std::string& table) {
  std::vector<std::string> out;
  Statement q(db, ("SELECT name FROM pragma_table_info('" + table + "')").c_str());
  while (q.step()) out.push_back(q.text(0));
  return out;
}

int64_t count(const Connection& db, const std::string& table, const char* where = "") {
  Statement q(db, ("SELECT count(*) FROM " + table + where).c_str());
  q.step();
  return q.integer(0);
}

std::vector<std::string> tablesOf(const Connection& db) {
  std::vector<std::string> out;
  Statement q(db, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name");
  while (q.step()) out.push_back(q.text(0));
  return out;
}

// The table a column refers to by its name: `id` its own table, `<x>_id` the
// table `<x>s` (subject_id → subjects, session_id → sessions, response_id →
// responses) when the schema has it. Those integer values are shifted by the
// referred table's offset: the largest id already in the output.
std::string referredTable(const std::string& table, const std::string& column,
                          const std::set<std::string>& tables) {
  if (column == "id") return table;
  if (column.size() > 3 && column.compare(column.size() - 3, 3, "_id") == 0) {
    const std::string t = column.substr(0, column.size() - 3) + "s";
    if (tables.count(t)) return t;
  }
  return {};
}

void copyInput(const Input& in, const Connection& into, MergedInput& report) {
  const std::vector<std::string> outTables = tablesOf(into);
  const std::set<std::string> tableSet(outTables.begin(), outTables.end());
  const std::vector<std::string> inTables = tablesOf(*in.db);
  const std::set<std::string> inSet(inTables.begin(), inTables.end());
  // Offsets first: a table's references use its parent's offset before the parent grows.
  std::map<std::string, int64_t> offset;
  for (const std::string& t : outTables) {
    const std::vector<std::string> cols = columnsOf(into, t);
    if (std::find(cols.begin(), cols.end(), "id") == cols.end()) continue;
    Statement q(into, ("SELECT coalesce(max(id), 0) FROM " + t).c_str());
    q.step();
    offset[t] = q.integer(0);
  }
  for (const std::string& t : outTables) {
    if (!copiedTable(t) || !inSet.count(t)) continue;  // a table newer than the input's schema
    const std::vector<std::string> inCols = columnsOf(*in.db, t);
    std::vector<std::string> cols;  // the output's columns the input has (older inputs: their defaults)
    for (const std::string& c : columnsOf(into, t))
      if (std::find(inCols.begin(), inCols.end(), c) != inCols.end()) cols.push_back(c);
    std::string list, marks;
    std::vector<int64_t> shift;
    for (const std::string& c : cols) {
      list += (list.empty() ? "" : ", ") + c;
      marks += marks.empty() ? "?" : ", ?";
      const std::string parent = referredTable(t, c, tableSet);
      shift.push_back(parent.empty() ? 0 : offset[parent]);
    }
    const int64_t before = count(into, t);
    Statement read(*in.db, ("SELECT " + list + " FROM " + t + " ORDER BY rowid").c_str());
    Statement write(into, ("INSERT INTO " + t + " (" + list + ") VALUES (" + marks + ")").c_str());
    while (read.step()) {
      for (size_t i = 0; i < cols.size(); ++i) {
        const int col = static_cast<int>(i);
        if (shift[i] != 0 && read.type(col) == SQLITE_INTEGER)
          write.bind(col + 1, read.integer(col) + shift[i]);
        else
          write.bindColumn(col + 1, read, col);
      }
      write.run();
      write.reset();
    }
    const int64_t expected = count(*in.db, t);
    if (count(into, t) - before != expected)
      throw InternalError("merge: " + std::to_string(count(into, t) - before) + " rows of " + t +
                          " copied from " + in.path.string() + ", which holds " + std::to_string(expected));
  }
  report.path = in.path.string();
  report.schemaVersion = in.version;
  report.subjects = count(*in.db, "subjects");
  report.responses = count(*in.db, "responses");
  report.liveResponses = count(*in.db, "responses", " WHERE undone = 0");
}

}  // namespace

MergeSummary mergeStudyDatabases(const std::vector<fs::path>& paths, const Connection& into) {
  if (paths.empty()) throw InputError({"", 0, "inputs"}, "no study database to merge");
  std::vector<Input> inputs;
  for (const fs::path& p : paths) {
    for (const Input& earlier : inputs) {
      std::error_code ec;
      if (fs::equivalent(earlier.path, p, ec))
        throw InputError({p.string()}, "given twice (also as " + earlier.path.string() +
                                           "): its answers would be counted twice");
    }
    inputs.push_back(openInput(p));
    checkSameStudy(inputs.front(), inputs.back());
  }
  // Every input is read in one snapshot (a station still writing cannot tear it).
  for (Input& in : inputs) in.db->exec("BEGIN");
  std::map<std::string, std::pair<std::string, int64_t>> owner;  // code → (file, live answers)
  for (const Input& in : inputs) {
    Statement q(
        *in.db,
        "SELECT s.code, (SELECT count(*) FROM responses r WHERE r.subject_id = s.id AND r.undone = 0) "
        "FROM subjects s ORDER BY s.id");
    while (q.step()) {
      const std::string code = q.text(0);
      const auto [it, fresh] = owner.emplace(code, std::make_pair(in.path.string(), q.integer(1)));
      if (!fresh)
        throw InputError({in.path.string(), 0, "subjects.code"},
                         "subject " + code + " is in " + it->second.first + " (" +
                             std::to_string(it->second.second) + " answers) and in " + in.path.string() +
                             " (" + std::to_string(q.integer(1)) +
                             " answers): subject codes must be unique across stations; give each "
                             "station its own codes");
    }
  }
  if (!tablesOf(into).empty()) throw InternalError("mergeStudyDatabases: the output database is not empty");
  MergeSummary summary;
  into.exec("BEGIN IMMEDIATE");
  try {
    for (int v = 1; v <= kSchemaVersion; ++v) into.exec(std::string(schemaSql(v)).c_str());
    Statement(into, "INSERT INTO meta VALUES ('schema_version', ?)")
        .bind(1, std::to_string(kSchemaVersion))
        .run();
    Statement(into, "INSERT INTO meta VALUES ('created_by', ?)").bind(1, versionLine()).run();
    {
      const Input& first = inputs.front();
      const std::vector<std::string> inCols = columnsOf(*first.db, "study");
      std::string list, marks;
      std::vector<std::string> cols;
      for (const std::string& c : columnsOf(into, "study"))
        if (std::find(inCols.begin(), inCols.end(), c) != inCols.end()) {
          cols.push_back(c);
          list += (list.empty() ? "" : ", ") + c;
          marks += marks.empty() ? "?" : ", ?";
        }
      Statement read(*first.db, ("SELECT " + list + " FROM study WHERE id = 1").c_str());
      read.step();
      Statement write(into, ("INSERT INTO study (" + list + ") VALUES (" + marks + ")").c_str());
      for (size_t i = 0; i < cols.size(); ++i)
        write.bindColumn(static_cast<int>(i) + 1, read, static_cast<int>(i));
      write.run();
    }
    std::string from;
    for (const Input& in : inputs) {
      MergedInput report;
      copyInput(in, into, report);
      from += (from.empty() ? "" : "; ") + report.path + " (schema " + std::to_string(report.schemaVersion) +
              ", " + std::to_string(report.subjects) + " subjects, " + std::to_string(report.responses) +
              " responses)";
      summary.subjects += report.subjects;
      summary.responses += report.responses;
      summary.liveResponses += report.liveResponses;
      summary.inputs.push_back(std::move(report));
    }
    Statement(into, "INSERT INTO meta VALUES ('merged_from', ?)").bind(1, utcNow() + " " + from).run();
    into.exec("COMMIT");
  } catch (...) {
    into.exec("ROLLBACK");
    throw;
  }
  for (Input& in : inputs) in.db->exec("COMMIT");
  return summary;
}

MergeSummary mergeStudyDatabasesToFile(const std::vector<fs::path>& inputs, const fs::path& output,
                                       bool force) {
  std::error_code ec;
  for (const fs::path& in : inputs)
    if (fs::equivalent(in, output, ec))
      throw InputError({output.string()}, "the output is one of the inputs: write the merge to a new file");
  const fs::path parent = output.parent_path().empty() ? fs::path(".") : output.parent_path();
  if (!fs::is_directory(parent, ec)) throw InputError({output.string()}, "its folder does not exist");
  if (fs::exists(output, ec)) {
    if (!force)
      throw InputError(
          {output.string()},
          "exists: a merge never overwrites a file (choose another -o, or --force to replace it)");
    for (const char* side : {"-wal", "-journal"})
      if (fs::exists(output.string() + side, ec))
        throw InputError({output.string()}, std::string("has a ") + side +
                                                " file beside it (a database in use, "
                                                "or not closed cleanly): it is not replaced");
  }
  AtomicOutput out(output);
  MergeSummary summary;
  {
    Connection db(out.tempPath().string(), Connection::Mode::ReadWriteCreate);
    summary = mergeStudyDatabases(inputs, db);
    db.close();  // rollback journal mode: the file is complete when closed
  }
  out.commit();
  return summary;
}

}  // namespace fala::study
