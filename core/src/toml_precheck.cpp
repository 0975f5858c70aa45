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
/// `badLineEnd` receives the offset of a non-ASCII character that is the first
/// one after a line-ending backslash of a multi-line basic string.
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

void checkTomlText(std::string_view text, const std::string& file) {
  int line = 1, depth = 0;  // depth: open [ and { of values
  bool lineStart = true;
  size_t i = 0;
  auto skipLine = [&] {
    while (i < text.size() && text[i] != '\n') ++i;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      lineStart = true;
      ++i;
    } else if (blank(c) || c == '\r') {
      ++i;
    } else if (c == '#') {
      skipLine();
    } else if (c == '"' || c == '\'') {
      size_t badLineEnd = std::string_view::npos;
      const size_t end = skipString(text, i, badLineEnd);
      if (badLineEnd != std::string_view::npos) {
        for (size_t j = i; j < badLineEnd; ++j) line += text[j] == '\n';
        throw InputError(
            {file, line, ""},
            "a line-ending backslash in a multi-line string is followed by a non-ASCII character, "
            "which toml++ 3.3.0 cannot read safely: put that character on the backslash's line");
      }
      for (size_t j = i; j < end; ++j) line += text[j] == '\n';
      i = end;
      lineStart = false;
    } else if (c == '[' && depth == 0 && lineStart) {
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
        throw InputError({file, line, ""}, "not valid TOML: a table header needs a key after '['");
      i = j;  // the key and closing brackets are read on as any text (closing ones at depth 0 are ignored)
      lineStart = false;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      throw InputError({file, line, ""},
                       "not valid TOML: a non-ASCII character outside a string or a comment (keys with "
                       "such characters must be quoted)");
    } else {
      if (c == '[' || c == '{') ++depth;
      if ((c == ']' || c == '}') && depth > 0) --depth;
      lineStart = false;
      ++i;
    }
  }
}

}  // namespace fala
