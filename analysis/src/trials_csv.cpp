// Trials CSV reader/writer (see trials.h).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "fala/analysis/trials.h"
#include "fala/core/csv.h"
#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/text.h"

namespace fala::analysis {

namespace {

double parseNumber(std::string_view s, const SourceLocation& at, std::string_view what) {
  const std::string_view t = text::trim(s);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
    throw InputError(at, "expected " + std::string(what) + ", got \"" + std::string(s) + "\"");
  return v;
}

bool parseCorrect(std::string_view s, const SourceLocation& at) {
  const std::string_view t = text::trim(s);
  if (t == "1" || t == "true" || t == "TRUE" || t == "True") return true;
  if (t == "0" || t == "false" || t == "FALSE" || t == "False") return false;
  throw InputError(at, "expected 0 or 1 (correct answer), got \"" + std::string(s) + "\"");
}

std::string requireText(std::string_view s, const SourceLocation& at) {
  const std::string_view t = text::trim(s);
  if (t.empty()) throw InputError(at, "expected a non-empty value");
  return std::string(t);
}

// Column positions in the header; -1 when absent.
struct Columns {
  int subject = -1, condition = -1, snr = -1, item = -1, correct = -1, response = -1, session = -1, rt = -1,
      mode = -1, trial = -1, fault = -1;
};

// Every field of a record (header included) must be UTF-8: subject codes and
// item ids are compared, printed and written to JSON as text.
void checkUtf8(const CsvRecord& rec, const std::vector<std::string>* header, const std::string& file) {
  for (size_t i = 0; i < rec.fields.size(); ++i) {
    size_t offset = 0;
    if (text::decodeUtf8(rec.fields[i], &offset)) continue;
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(rec.fields[i][offset]));
    const std::string column =
        header && i < header->size() ? (*header)[i] : "column " + std::to_string(i + 1);
    throw InputError({file, rec.line, column}, "not valid UTF-8 (byte " + std::string(byte) + " at byte " +
                                                   std::to_string(offset + 1) +
                                                   " of the field): save the file as UTF-8");
  }
}

Columns mapHeader(const CsvRecord& header, const std::string& file) {
  std::map<std::string, int> index;
  for (size_t i = 0; i < header.fields.size(); ++i) {
    const std::string name(text::trim(header.fields[i]));
    if (index.count(name)) throw InputError({file, header.line, name}, "column appears twice in the header");
    index[name] = static_cast<int>(i);
  }
  auto find = [&](const char* name) { return index.count(name) ? index[name] : -1; };
  Columns c{find("subject"), find("condition"), find("snr_db"),        find("item"),
            find("correct"), find("response"),  find("session"),       find("rt_ms"),
            find("mode"),    find("trial"),     find("playback_fault")};
  std::vector<std::string> names;
  for (const auto& [name, _] : index) names.push_back(name);
  for (std::string_view required : kRequiredColumns) {
    if (index.count(std::string(required))) continue;
    std::string msg = "missing required column (the header needs subject,condition,snr_db,item,correct)";
    const auto close = text::closeMatches(required, names);
    if (!close.empty()) msg += "; the header has \"" + close.front() + "\": a misspelling?";
    throw InputError({file, header.line, std::string(required)}, msg);
  }
  return c;
}

Trial parseRow(const CsvRecord& row, const Columns& c, const std::vector<std::string>& header,
               const std::string& file) {
  if (row.fields.size() != header.size())
    throw InputError({file, row.line}, "expected " + std::to_string(header.size()) +
                                           " fields as in the header, got " +
                                           std::to_string(row.fields.size()));
  auto at = [&](int col) { return SourceLocation{file, row.line, header[static_cast<size_t>(col)]}; };
  auto field = [&](int col) -> const std::string& { return row.fields[static_cast<size_t>(col)]; };
  Trial t;
  t.line = row.line;
  t.subject = requireText(field(c.subject), at(c.subject));
  t.condition = requireText(field(c.condition), at(c.condition));
  t.snr_db = parseNumber(field(c.snr), at(c.snr), "an SNR in dB (a number)");
  t.item = requireText(field(c.item), at(c.item));
  t.correct = parseCorrect(field(c.correct), at(c.correct));
  if (c.response >= 0) t.response = std::string(text::trim(field(c.response)));
  if (c.session >= 0) t.session = std::string(text::trim(field(c.session)));
  if (c.rt >= 0 && !text::trim(field(c.rt)).empty())
    t.rt_ms = parseNumber(field(c.rt), at(c.rt), "a response time in ms (a number or empty)");
  if (c.mode >= 0) {
    // The session mode of the study database (docs/database.md): "gui" for a subject, "simulated".
    const std::string mode(text::trim(field(c.mode)));
    if (mode != "gui" && mode != "simulated" && !mode.empty())
      throw InputError(at(c.mode),
                       "expected a session mode, \"gui\" or \"simulated\" (or empty), got \"" + mode + "\"");
    t.simulated = mode == "simulated";
  }
  if (c.fault >= 0) t.playback_fault = std::string(text::trim(field(c.fault)));
  return t;
}

}  // namespace

TrialSet parseTrialsCsv(std::string_view textIn, const std::string& file) {
  const std::vector<CsvRecord> records = parseCsv(textIn, file);
  if (records.empty())
    throw InputError({file, 1}, "empty file: expected a header with subject,condition,snr_db,item,correct");
  const CsvRecord& header = records.front();
  checkUtf8(header, nullptr, file);
  const Columns cols = mapHeader(header, file);
  std::vector<std::string> names;
  for (const auto& f : header.fields) names.emplace_back(text::trim(f));
  // A (subject, trial) pair is one presentation: a repeated pair (a file
  // appended to itself, two exports joined) would count the same answers twice.
  std::map<std::pair<std::string, std::string>, int> seen;  // (subject, trial) → line
  TrialSet set;
  set.source = file;
  set.format = "csv";
  set.trials.reserve(records.size() - 1);
  bool allResponses = cols.response >= 0;
  for (size_t r = 1; r < records.size(); ++r) {
    checkUtf8(records[r], &names, file);
    set.trials.push_back(parseRow(records[r], cols, names, file));
    if (cols.trial >= 0 && records[r].fields.size() == names.size()) {
      const std::string trial(text::trim(records[r].fields[static_cast<size_t>(cols.trial)]));
      if (trial.empty())
        throw InputError({file, records[r].line, "trial"}, "expected a trial number, got an empty field");
      const auto [it, fresh] =
          seen.emplace(std::make_pair(set.trials.back().subject, trial), records[r].line);
      if (!fresh)
        throw InputError(
            {file, records[r].line, "trial"},
            "subject " + set.trials.back().subject + " trial " + trial + " appears twice (lines " +
                std::to_string(it->second) + " and " + std::to_string(records[r].line) +
                "): each (subject, trial) must be one row, or the same answers would count twice");
    }
    if (set.trials.back().response.empty()) allResponses = false;
  }
  set.hasResponse = allResponses && !set.trials.empty();
  return set;
}

TrialSet readTrials(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError({path.string()}, "no such file: expected a study database or a trials CSV");
  if (isSqliteFile(path)) return readStudyDatabase(path);
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".csv" || ext == ".txt") return parseTrialsCsv(readFile(path), path.string());
  if (ext == ".db" || ext == ".sqlite" || ext == ".sqlite3")
    throw InputError({path.string()},
                     "not an SQLite database: expected a fala study database "
                     "(fala session run/simulate --db) or a trials CSV");
  throw InputError({path.string()}, "unsupported trials file type \"" + ext +
                                        "\" (expected a fala study database or a .csv export with "
                                        "subject,condition,snr_db,item,correct)");
}

std::string trialsToCsv(const TrialSet& set) {
  std::string out = "subject,session,trial,stimulus,item,condition,snr_db,response,correct,rt_ms\n";
  char snr[32];
  int index = 0;
  for (const Trial& t : set.trials) {
    std::snprintf(snr, sizeof snr, "%.17g", t.snr_db);
    const std::string stimulus = t.item + "_" + t.condition + "_" + snr;
    std::string rt;
    if (t.rt_ms) {
      char b[32];
      std::snprintf(b, sizeof b, "%.17g", *t.rt_ms);
      rt = b;
    }
    out += csvLine({t.subject, t.session, std::to_string(++index), stimulus, t.item, t.condition, snr,
                    t.response, t.correct ? "1" : "0", rt});
  }
  return out;
}

}  // namespace fala::analysis
