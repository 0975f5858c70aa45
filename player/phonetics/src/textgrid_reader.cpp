// Praat TextGrid reader, long and short text formats.
//
// Both formats carry the same sequence of values (strings, numbers, the
// <exists> flag); the long format adds labels such as `xmin =` and
// `intervals [3]:`. The tokenizer drops those known labels, so one parser
// reads both. Strings are Praat strings: "" inside stands for one quote.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "fala/core/error.h"
#include "fala/core/text.h"

#include "reader_common.h"

namespace fala::phonetics::detail {
namespace {

struct Token {
  enum Kind { String, Number, Flag, Other } kind = Other;
  std::string text;
  double number = 0;
  int line = 0;
};

bool isLongFormatLabel(std::string_view word) {
  while (!word.empty() && (word.back() == '=' || word.back() == ':' || word.back() == '?'))
    word.remove_suffix(1);
  std::string w(word);
  std::transform(w.begin(), w.end(), w.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const char* const kLabels[] = {"",     "file",  "type", "object", "class",     "xmin",
                                        "xmax", "tiers", "size", "item",   "intervals", "points",
                                        "name", "text",  "mark", "number", "time"};
  return std::any_of(std::begin(kLabels), std::end(kLabels), [&](const char* l) { return w == l; });
}

class Tokenizer {
 public:
  Tokenizer(std::string_view text, const std::string& name) : s_(text), name_(name) {}

  std::vector<Token> all() {
    std::vector<Token> out;
    while (auto t = next()) out.push_back(std::move(*t));
    return out;
  }

 private:
  std::optional<Token> next() {
    for (;;) {
      skipSpace();
      if (i_ >= s_.size()) return std::nullopt;
      const char c = s_[i_];
      if (c == '"') return string();
      if (c == '!') {
        skipLine();
        continue;
      }  // short-format comment
      if (c == '[') {
        skipBracket();
        continue;
      }  // "item [1]:", "intervals [2]:"
      Token t = word();
      if (t.kind != Token::Other || !isLongFormatLabel(t.text)) return t;
    }
  }

  void skipSpace() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) {
      if (s_[i_] == '\n') ++line_;
      ++i_;
    }
  }
  void skipLine() {
    while (i_ < s_.size() && s_[i_] != '\n') ++i_;
  }
  void skipBracket() {
    const int start = line_;
    while (i_ < s_.size() && s_[i_] != ']') {
      if (s_[i_] == '\n') throw InputError({name_, start}, "unclosed '[' in an item or interval label");
      ++i_;
    }
    if (i_ >= s_.size()) throw InputError({name_, start}, "file ends inside '[...]' (truncated file?)");
    ++i_;
  }
  Token string() {
    Token t{Token::String, {}, 0, line_};
    ++i_;
    for (;;) {
      if (i_ >= s_.size())
        throw InputError({name_, t.line},
                         "string starting here never ends: missing closing '\"' (truncated file?)");
      const char c = s_[i_++];
      if (c == '"') {
        if (i_ < s_.size() && s_[i_] == '"') {
          t.text += '"';
          ++i_;
          continue;
        }  // Praat's "" escape
        return t;
      }
      if (c == '\n') ++line_;
      t.text += c;
    }
  }
  Token word() {
    Token t{Token::Other, {}, 0, line_};
    while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_])) && s_[i_] != '"' &&
           s_[i_] != '[')
      t.text += s_[i_++];
    if (t.text == "<exists>" || t.text == "<absent>") {
      t.kind = Token::Flag;
    } else if (auto v = parseNumber(t.text)) {
      t.kind = Token::Number;
      t.number = *v;
    }
    return t;
  }

  std::string_view s_;
  const std::string& name_;
  size_t i_ = 0;
  int line_ = 1;
};

struct Tier {
  std::string cls;  // "IntervalTier" or "TextTier"
  std::string name;
  int line = 0;
  RawTier data;  // points: start == end == time
};

class Parser {
 public:
  Parser(std::vector<Token> tokens, const std::string& name) : t_(std::move(tokens)), name_(name) {}

  std::vector<Tier> parse() {
    header();
    const double xmin = number("xmin of the TextGrid"), xmax = number("xmax of the TextGrid");
    if (xmin > xmax) fail(last_, "TextGrid xmin is greater than its xmax");
    const Token& flag = take("the tiers flag <exists>");
    if (flag.kind != Token::Flag)
      fail(flag, "expected <exists> or <absent> after xmax, found \"" + text::excerpt(flag.text) + "\"");
    if (flag.text == "<absent>") fail(flag, "the TextGrid has no tiers: expected a phone tier");
    const size_t n = count("number of tiers");
    std::vector<Tier> tiers;
    for (size_t k = 0; k < n; ++k) tiers.push_back(tier(k + 1, n));
    if (pos_ < t_.size())
      fail(t_[pos_], "unexpected content after the last of the " + std::to_string(n) +
                         " declared tiers: a tier has more intervals than its declared size, or the tier "
                         "count is wrong");
    return tiers;
  }

 private:
  [[noreturn]] void fail(const Token& at, const std::string& message) const {
    throw InputError({name_, at.line}, message);
  }
  [[noreturn]] void truncated(const std::string& what) const {
    throw InputError({name_, last_.line}, "file ends where " + what + " was expected (truncated file?)");
  }
  const Token& take(const std::string& what) {
    if (pos_ >= t_.size()) truncated(what);
    last_ = t_[pos_];
    return t_[pos_++];
  }
  std::string string(const std::string& what) {
    const Token& t = take(what);
    if (t.kind != Token::String)
      fail(t, "expected a quoted string for " + what + ", found \"" + text::excerpt(t.text) + "\"");
    return t.text;
  }
  double number(const std::string& what) {
    const Token& t = take(what);
    if (t.kind != Token::Number) {
      const std::string lower = [&] {
        std::string l = t.text;
        for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return l;
      }();
      const bool nonFinite = lower.find("nan") != std::string::npos ||
                             lower.find("inf") != std::string::npos ||
                             lower.find("undefined") != std::string::npos;
      fail(t, std::string(nonFinite ? "expected a finite number" : "expected a number") + " for " + what +
                  ", found \"" + text::excerpt(t.text) + "\"");
    }
    return t.number;
  }
  size_t count(const std::string& what) {
    const double v = number(what);
    // Every element takes at least one token, which bounds a sane count.
    if (v < 0 || v != std::floor(v) || v > static_cast<double>(t_.size()))
      fail(last_, "expected a whole, non-negative " + what + " that fits the file, found " + last_.text);
    return static_cast<size_t>(v);
  }
  void header() {
    if (t_.empty()) throw InputError({name_, 1}, "no TextGrid content: expected File type = \"ooTextFile\"");
    const Token& ft = take("File type");
    if (ft.kind == Token::String && ft.text == "ooBinaryFile")
      fail(ft, "binary TextGrid: save it from Praat as a text file (long or short format)");
    if (ft.kind != Token::String || ft.text != "ooTextFile")
      fail(ft, "not a Praat text file: expected File type = \"ooTextFile\" on the first line");
    const std::string cls = string("Object class");
    if (cls != "TextGrid") fail(last_, "Praat object class is \"" + cls + "\": expected \"TextGrid\"");
  }
  Tier tier(size_t index, size_t total) {
    const std::string where = "tier " + std::to_string(index) + " of " + std::to_string(total);
    Tier tier;
    tier.cls = string("the class of " + where);
    tier.line = last_.line;
    if (tier.cls != "IntervalTier" && tier.cls != "TextTier")
      fail(last_, "unknown tier class \"" + tier.cls + "\": expected \"IntervalTier\" or \"TextTier\"");
    tier.name = string("the name of " + where);
    tier.data.xmin_s = number("xmin of " + where);
    tier.data.xmax_s = number("xmax of " + where);
    const bool points = tier.cls == "TextTier";
    const size_t n = count(std::string("number of ") + (points ? "points" : "intervals") + " in " + where);
    for (size_t k = 0; k < n; ++k) {
      const std::string what = (points ? "point " : "interval ") + std::to_string(k + 1) + " of " +
                               std::to_string(n) + " in tier \"" + text::excerpt(tier.name) + "\"";
      RawInterval iv;
      iv.start_s = number(points ? "the time of " + what : "xmin of " + what);
      iv.line = last_.line;
      iv.end_s = points ? iv.start_s : number("xmax of " + what);
      iv.label = string("the text of " + what);
      tier.data.intervals.push_back(std::move(iv));
    }
    return tier;
  }

  std::vector<Token> t_;
  const std::string& name_;
  size_t pos_ = 0;
  Token last_;
};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string tierList(const std::vector<Tier>& tiers) {
  std::vector<std::string> names;
  for (const auto& t : tiers) names.push_back("\"" + text::excerpt(t.name) + "\" (" + t.cls + ")");
  return text::join(names, ", ");
}

const Tier* findByName(const std::vector<Tier>& tiers, std::initializer_list<std::string_view> names) {
  for (const auto& t : tiers)
    for (auto n : names)
      if (lower(text::trim(t.name)) == n) return &t;
  return nullptr;
}

// MFA's multi-speaker TextGrids name their tiers "<speaker> - phones" and
// "<speaker> - words": the only tier whose name ends so, when there is one.
const Tier* findSpeakerTier(const std::vector<Tier>& tiers, std::string_view suffix) {
  const Tier* found = nullptr;
  for (const auto& t : tiers) {
    if (t.cls != "IntervalTier" || !lower(text::trim(t.name)).ends_with(suffix)) continue;
    if (found) return nullptr;
    found = &t;
  }
  return found;
}

const Tier& choosePhoneTier(const std::vector<Tier>& tiers, const ReadOptions& options,
                            const std::string& name) {
  const Tier* chosen = nullptr;
  if (!options.phoneTier.empty()) {
    for (const auto& t : tiers)
      if (t.name == options.phoneTier) {
        chosen = &t;
        break;
      }
    if (!chosen)
      throw InputError(
          {name, 0}, "no tier named \"" + options.phoneTier + "\" for the phones; tiers: " + tierList(tiers));
  } else if (!(chosen = findByName(tiers, {"phones", "phone", "segments"})) &&
             !(chosen = findSpeakerTier(tiers, " - phones"))) {
    std::vector<const Tier*> intervalTiers;
    for (const auto& t : tiers)
      if (t.cls == "IntervalTier") intervalTiers.push_back(&t);
    if (intervalTiers.size() != 1)
      throw InputError({name, 0},
                       "cannot tell which tier holds the phones: no tier is named phones, phone or "
                       "segments, and there are " +
                           std::to_string(intervalTiers.size()) + " interval tiers (" + tierList(tiers) +
                           "); name the phone tier explicitly");
    chosen = intervalTiers.front();
  }
  if (chosen->cls != "IntervalTier")
    throw InputError({name, chosen->line}, "tier \"" + chosen->name +
                                               "\" is a point tier (TextTier): the phone "
                                               "tier must be an interval tier");
  return *chosen;
}

const Tier* chooseWordTier(const std::vector<Tier>& tiers, const ReadOptions& options,
                           const std::string& name) {
  if (!options.wordTier.empty()) {
    for (const auto& t : tiers)
      if (t.name == options.wordTier) {
        if (t.cls != "IntervalTier")
          throw InputError({name, t.line}, "tier \"" + text::excerpt(t.name) +
                                               "\" is a point tier: the words tier must be an "
                                               "interval tier");
        return &t;
      }
    throw InputError({name, 0},
                     "no tier named \"" + options.wordTier + "\" for the words; tiers: " + tierList(tiers));
  }
  const Tier* t = findByName(tiers, {"words", "word", "orthography"});
  if (!t) t = findSpeakerTier(tiers, " - words");
  return t && t->cls == "IntervalTier" ? t : nullptr;
}

}  // namespace

Transcription readTextGrid(const std::string& utf8, const std::string& name, const ReadOptions& options) {
  std::vector<Tier> tiers = Parser(Tokenizer(utf8, name).all(), name).parse();
  if (tiers.empty()) throw InputError({name, 0}, "the TextGrid has no tiers: expected a phone tier");
  const Tier& phones = choosePhoneTier(tiers, options, name);
  Transcription out;
  out.sourceFile = name;
  out.phones = assemblePhones(phones.data, name, options.scheme);
  if (const Tier* words = chooseWordTier(tiers, options, name); words && words != &phones)
    out.words = assembleWords(words->data, name);
  return out;
}

}  // namespace fala::phonetics::detail
