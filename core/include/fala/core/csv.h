// RFC 4180 CSV: reading with line numbers (for error messages) and writing
// with quoting only where needed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fala {

/// One parsed record and the 1-based physical line where it starts.
struct CsvRecord {
  int line = 0;
  std::vector<std::string> fields;
};

/// Parses RFC 4180 text: comma separated, CRLF or LF line ends, double-quoted
/// fields may hold commas, line breaks and doubled quotes (""). A UTF-8 BOM is
/// skipped; completely empty lines are ignored. Throws InputError naming
/// `file` and the line of an unterminated quote or a quote inside an unquoted field.
std::vector<CsvRecord> parseCsv(std::string_view text, const std::string& file);

/// A field quoted when it holds a comma, quote, CR or LF (RFC 4180 §2.6–2.7).
std::string csvField(std::string_view value);

/// Joins fields into one CSV line ending in "\n".
std::string csvLine(const std::vector<std::string>& fields);

}  // namespace fala
