// Byte-level decoding of transcription files: BOMs, UTF-16, line ends, and
// clear errors for encodings fala does not read.
#include <charconv>
#include <cmath>
#include <cstdint>

#include "fala/core/error.h"
#include "fala/core/text.h"

#include "reader_common.h"

namespace fala::phonetics::detail {
namespace {

int lineAt(std::string_view bytes, size_t offset, size_t step = 1) {
  int line = 1;
  for (size_t i = 0; i < offset && i < bytes.size(); i += step)
    if (bytes[i] == '\n') ++line;
  return line;
}

// UTF-16 code units → code points; throws on unpaired surrogates / odd length.
std::u32string decodeUtf16(std::string_view body, bool bigEndian, const std::string& name) {
  if (body.size() % 2 != 0)
    throw InputError({name, 0}, "UTF-16 text has an odd number of bytes (truncated file?)");
  std::u32string out;
  out.reserve(body.size() / 2);
  int line = 1;
  auto unit = [&](size_t i) -> char32_t {
    const auto a = static_cast<unsigned char>(body[i]), b = static_cast<unsigned char>(body[i + 1]);
    return bigEndian ? (char32_t(a) << 8 | b) : (char32_t(b) << 8 | a);
  };
  for (size_t i = 0; i < body.size(); i += 2) {
    char32_t u = unit(i);
    if (u >= 0xD800 && u <= 0xDBFF && i + 3 < body.size() && unit(i + 2) >= 0xDC00 && unit(i + 2) <= 0xDFFF) {
      u = 0x10000 + ((u - 0xD800) << 10) + (unit(i + 2) - 0xDC00);
      i += 2;
    } else if (u >= 0xD800 && u <= 0xDFFF) {
      throw InputError({name, line}, "invalid UTF-16: unpaired surrogate");
    }
    if (u == 0) throw InputError({name, line}, "NUL character in UTF-16 text (binary file?)");
    if (u == '\n') ++line;
    out.push_back(u);
  }
  return out;
}

std::string normaliseLineEnds(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\r') {
      out += '\n';
      if (i + 1 < s.size() && s[i + 1] == '\n') ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

void rejectNul(std::string_view bytes, const std::string& name) {
  const size_t nul = bytes.find('\0');
  if (nul == std::string_view::npos) return;
  // Text in UTF-16 without a BOM has a NUL in every other byte of ASCII text.
  size_t evenNul = 0, oddNul = 0;
  const size_t n = std::min<size_t>(bytes.size(), 4096);
  for (size_t i = 0; i < n; ++i)
    if (bytes[i] == '\0') (i % 2 ? oddNul : evenNul)++;
  const bool utf16ish = (evenNul + oddNul) * 4 >= n && (evenNul == 0 || oddNul == 0);
  if (utf16ish)
    throw InputError({name, 1},
                     "looks like UTF-16 without a byte-order mark; save it as UTF-8 or as UTF-16 "
                     "with a BOM (Praat: Save as text file)");
  throw InputError({name, lineAt(bytes, nul)},
                   "NUL byte at offset " + std::to_string(nul) + ": binary data, not a text transcription");
}

}  // namespace

std::string decodeText(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw InputError({name, 0}, "empty file: expected a timed phonetic transcription");
  std::string utf8;
  if (bytes.size() >= 2 && (bytes.substr(0, 2) == "\xFF\xFE" || bytes.substr(0, 2) == "\xFE\xFF")) {
    const bool be = bytes[0] == '\xFE';
    utf8 = text::encodeUtf8(decodeUtf16(bytes.substr(2), be, name));
  } else {
    if (bytes.size() >= 3 && bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
    rejectNul(bytes, name);
    size_t bad = 0;
    if (!text::decodeUtf8(bytes, &bad))
      throw InputError(
          {name, lineAt(bytes, bad)},
          "invalid UTF-8 at byte " + std::to_string(bad) +
              " (expected UTF-8, or UTF-16 with a byte-order mark; Latin-1 files must be converted)");
    utf8.assign(bytes);
  }
  return normaliseLineEnds(utf8);
}

std::optional<double> parseNumber(std::string_view token) {
  if (token.empty()) return std::nullopt;
  if (token.front() == '+') token.remove_prefix(1);  // from_chars rejects a leading '+'
  double value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace fala::phonetics::detail
