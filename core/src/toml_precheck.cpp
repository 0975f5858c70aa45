#include "fala/core/toml_precheck.h"

#include "fala/core/error.h"

namespace fala {
namespace {

bool blank(char c) {
  return c == ' ' || c == '\t';
}

bool keyStart(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '"' || c == '\'';
}

/// Past the end of a string starting at text[i] (a quote), single- or
/// multi-line, basic (backslash escapes) or literal, as TOML 1.0 reads it.
/// `badLineEnd` receives the offset of a non-ASCII character right after a
/// backslash of a multi-line basic string, or first after a line-ending one.
size_t skipString(std::string_view text, size_t i, size_t& badLineEnd) {
  const char q = text[i];
  const bool basic = q == '"';
  if (text.substr(i, 3) == std::string_view(q == '"' ? "\"\"\"" : "'''")) {
    for (size_t j = i + 3; j < text.size(); ++j) {
      if (basic && text[j] == '\\') {
        size_t k = j + 1;
        while (k < text.size() && (blank(text[k]) || text[k] == '\r' || text[k] == '\n')) ++k;
        const bool lineEnd = text.find('\n', j + 1) < k;
        if (lineEnd && k < text.size() && static_cast<unsigned char>(text[k]) >= 0x80) badLineEnd = k;
        // "\ˈ" is no escape, but toml++ tests the character for whitespace first.
        if (j + 1 < text.size() && static_cast<unsigned char>(text[j + 1]) >= 0x80) badLineEnd = j + 1;
        ++j;
      } else if (text.substr(j, 3) == text.substr(i, 3)) {
        j += 3;
        for (int extra = 0; extra < 2 && j < text.size() && text[j] == q; ++extra)
          ++j;  // """" ends with a quote
        return j;
      }
    }
    return text.size();
  }
  for (size_t j = i + 1; j < text.size(); ++j) {
    if (basic && text[j] == '\\')
      ++j;
    else if (text[j] == q || text[j] == '\n')
      return j + 1;
  }
  return text.size();
}

}  // namespace

/// toml++'s value terminators (is_value_terminator for ASCII).
bool terminator(char c) {
  return blank(c) || (c >= '\n' && c <= '\r') || c == ',' || c == ']' || c == '}' || c == '#';
}

// Line and column (1-based, in code points) of byte `at`, for the message.
static SourceLocation locate(std::string_view text, size_t at, const std::string& file) {
  SourceLocation where{file, 1, "", 1};
  for (size_t j = 0; j < at && j < text.size(); ++j) {
    if (text[j] == '\n') {
      ++where.line;
      where.column = 1;
    } else if ((static_cast<unsigned char>(text[j]) & 0xC0) != 0x80) {
      ++where.column;
    }
  }
  return where;
}

void checkTomlText(std::string_view text, const std::string& file) {
  std::string open;          // brackets of values, innermost last: '[' array, '{' inline table
  bool lineStart = true;     // only blanks since the last newline
  bool expectValue = false;  // the next token is a value (after '=', or in an array)
  size_t i = 0;
  auto fail = [&](size_t at, const std::string& what) { throw InputError(locate(text, at, file), what); };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      lineStart = true;
      if (open.empty()) expectValue = false;
      ++i;
    } else if (blank(c) || c == '\r') {
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      size_t badLineEnd = std::string_view::npos;
      const size_t end = skipString(text, i, badLineEnd);
      if (badLineEnd != std::string_view::npos) {
        fail(badLineEnd,
             "a backslash in a multi-line string is followed by a non-ASCII character (directly: not an "
             "escape; or on the next line, after a line-ending backslash), which toml++ 3.3.0 cannot read "
             "safely: remove the backslash or put that character on its line");
      }
      i = end;
      lineStart = false;
      expectValue = false;
    } else if (c == '[' && open.empty() && lineStart) {
      // A table header: what toml++ would hand its key parser.
      size_t j = i + 1;
      bool spaced = false;
      while (j < text.size() && blank(text[j])) spaced = true, ++j;
      if (j < text.size() && text[j] == '[' && !spaced) {
        ++j;
        while (j < text.size() && blank(text[j])) spaced = true, ++j;
        spaced = false;  // "[[ [" reaches the key parser too
      }
      if (j < text.size() && !keyStart(text[j]) && text[j] != ']' && !(text[j] == '[' && spaced))
        fail(j, "not valid TOML: a table header needs a key after '['");
      i = j;  // the key and the closing brackets are read on as any text
      lineStart = false;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      fail(i,
           "not valid TOML: a non-ASCII character outside a string or a comment (keys with such characters "
           "must be quoted)");
    } else if (expectValue && c == '[') {
      open += '[';
      ++i;
      lineStart = false;
    } else if (expectValue && c == '{') {
      open += '{';
      expectValue = false;  // a key comes first
      ++i;
      lineStart = false;
    } else if (expectValue && !terminator(c)) {
      // A bare value (number, date, boolean, inf, nan): toml++ reads on to
      // the next terminator, also into a string that follows without one.
      size_t j = i;
      auto scan = [&] {
        while (j < text.size() && !terminator(text[j])) {
          if (static_cast<unsigned char>(text[j]) >= 0x80)
            fail(j, "not valid TOML: a value runs into a non-ASCII character (a separator is missing)");
          ++j;
        }
      };
      scan();
      // "1979-05-27 07:32:00": toml++ reads on past the space of a date-time.
      if (j - i == 10 && text[i + 4] == '-' && text[i + 7] == '-' && j + 1 < text.size() && text[j] == ' ' &&
          text[j + 1] >= '0' && text[j + 1] <= '9') {
        ++j;
        scan();
      }
      i = j;
      expectValue = false;
      lineStart = false;
    } else {
      // toml++ hands '}' to its value parser where an array expects a value
      // (an assertion in a debug build).
      if (c == '}' && expectValue && !open.empty() && open.back() == '[')
        fail(i, "not valid TOML: '}' where an array value is expected");
      if (c == '=') expectValue = true;
      if (c == ',' && !open.empty()) expectValue = open.back() == '[';
      if ((c == ']' || c == '}') && !open.empty()) {
        open.pop_back();
        expectValue = false;
      }
      lineStart = false;
      ++i;
    }
  }
}

}  // namespace fala
