// Small text utilities: UTF-8 handling and edit distance for "did you mean".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fala::text {

/// Decodes UTF-8 into code points; std::nullopt at the first invalid byte
/// (errorOffset, when given, receives its byte offset).
std::optional<std::u32string> decodeUtf8(std::string_view s, size_t* errorOffset = nullptr);

/// Encodes code points as UTF-8.
std::string encodeUtf8(std::u32string_view s);

/// Levenshtein distance over code points (bytes when s is not valid UTF-8).
size_t editDistance(std::string_view a, std::string_view b);

/// The candidates closest to `word` (at most `maxResults`, distance ≤ maxDistance),
/// best first, ties in the candidates' order. Linear in the length of `word`
/// for short candidates: a candidate whose length differs by more than
/// maxDistance is skipped without computing the distance.
std::vector<std::string> closeMatches(std::string_view word, const std::vector<std::string>& candidates,
                                      size_t maxResults = 3, size_t maxDistance = 2);

/// Outside input as a message may quote it: `s` itself when it has at most
/// `maxCodePoints` code points, else its first `maxCodePoints` followed by
/// "…" and the full size ("… (5000000 bytes)"), never cutting a UTF-8 sequence.
std::string excerpt(std::string_view s, size_t maxCodePoints = 80);

/// Leading and trailing ASCII whitespace removed.
std::string_view trim(std::string_view s);

/// Splits on runs of ASCII whitespace.
std::vector<std::string_view> splitWhitespace(std::string_view s);

/// The lines of `s` split at '\n' (a '\r' before it stays in the line; a
/// final line without '\n' counts, so "a\nb" and "a\nb\n" give {"a", "b"} and
/// {"a", "b", ""}). Line n (1-based, as errors report it) is element n − 1.
std::vector<std::string_view> splitLines(std::string_view s);

/// Joins with a separator.
std::string join(const std::vector<std::string>& parts, std::string_view sep);

}  // namespace fala::text
