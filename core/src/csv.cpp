#include "fala/core/csv.h"

#include "fala/core/error.h"

namespace fala {

namespace {

// State of a small RFC 4180 scanner over the whole text.
struct CsvScanner {
  std::string_view text;
  const std::string& file;
  size_t pos = 0;
  int line = 1;

  bool atEnd() const { return pos >= text.size(); }

  // Reads one field starting at pos; leaves pos on the delimiter (',', '\r', '\n' or end).
  std::string field() {
    std::string out;
    if (!atEnd() && text[pos] == '"') {
      const int startLine = line;
      ++pos;
      while (true) {
        if (atEnd())
          throw InputError({file, startLine}, "quoted field is never closed (expected a closing \")");
        const char c = text[pos++];
        if (c == '"') {
          if (!atEnd() && text[pos] == '"') {
            out.push_back('"');
            ++pos;
            continue;
          }
          break;
        }
        if (c == '\n') ++line;
        out.push_back(c);
      }
      if (!atEnd() && text[pos] != ',' && text[pos] != '\r' && text[pos] != '\n')
        throw InputError({file, line}, "unexpected text after a closing quote (expected , or end of line)");
      return out;
    }
    while (!atEnd() && text[pos] != ',' && text[pos] != '\r' && text[pos] != '\n') {
      if (text[pos] == '"')
        throw InputError({file, line},
                         "quote inside an unquoted field (quote the whole field and double the \")");
      out.push_back(text[pos++]);
    }
    return out;
  }

  // Consumes a line end if present; returns true when one (or the end) was reached.
  bool lineEnd() {
    if (atEnd()) return true;
    if (text[pos] == '\r') {
      ++pos;
      if (!atEnd() && text[pos] == '\n') ++pos;
      ++line;
      return true;
    }
    if (text[pos] == '\n') {
      ++pos;
      ++line;
      return true;
    }
    return false;
  }
};

}  // namespace

std::vector<CsvRecord> parseCsv(std::string_view text, const std::string& file) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  CsvScanner s{text, file};
  std::vector<CsvRecord> records;
  while (!s.atEnd()) {
    CsvRecord rec;
    rec.line = s.line;
    if (s.lineEnd()) continue;  // an empty line
    while (true) {
      rec.fields.push_back(s.field());
      if (!s.atEnd() && s.text[s.pos] == ',') {
        ++s.pos;
        continue;
      }
      s.lineEnd();
      break;
    }
    records.push_back(std::move(rec));
  }
  return records;
}

std::string csvField(std::string_view value) {
  if (value.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(value);
  std::string out = "\"";
  for (char c : value) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

std::string csvLine(const std::vector<std::string>& fields) {
  std::string out;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) out.push_back(',');
    out += csvField(fields[i]);
  }
  out.push_back('\n');
  return out;
}

}  // namespace fala
