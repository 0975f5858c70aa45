// A check run on TOML text before toml++ parses it (protocols, viseme models),
// refusing three kinds of input that toml++ 3.3.0 (Debian 12) cannot read
// safely; both found by fuzz/protocol_fuzzer (docs/fuzzing.md):
//  - a table header whose first character after "[" or "[[" is neither a key
//    character nor a quote ("[[[1]]]", "[[=", "[#"): toml++ calls its key
//    parser against that function's precondition (a debug build aborts on an
//    assertion; fixed upstream in marzer/tomlplusplus PR #301);
//  - a '}' where an array expects a value ("a = [}"): toml++ hands it to its
//    value parser against that function's precondition (an assertion);
//  - a non-ASCII character where toml++ tests for whitespace: outside strings
//    and comments (never valid TOML), right after a backslash of a
//    multi-line string (no valid escape), or first after a line-ending
//    backslash of one. Its whitespace test reaches
//    __builtin_unreachable() for most code points in U+00A1–U+0499 (IPA
//    included), U+2C4E–U+3047 and U+FB26–U+FEFE: undefined behaviour, also in
//    the release build.
#pragma once

#include <string>
#include <string_view>

namespace fala {

/// Throws InputError at `file`:line:col for any problem above (parseToml of
/// toml_reader.h runs it before toml++; use that). Text it finds
/// nothing wrong in is left to toml++, which reports every other error. Valid
/// TOML passes, except a multi-line string's line-ending backslash followed
/// by a non-ASCII character (the message says how to write it instead).
void checkTomlText(std::string_view text, const std::string& file);

}  // namespace fala
