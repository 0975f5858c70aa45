// Lookup of phone spellings in the inventory: stress/length stripping, pause
// labels, per-scheme alias tables with a fixed precedence, close matches.
#include "fala/phonetics/inventory.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <unordered_map>

#include "fala/core/text.h"
#include "fala/phonetics/phone.h"

namespace fala::phonetics {

struct Inventory::Tables {
  // One map per AliasScheme except Any; index = phone position in phones_.
  std::unordered_map<std::string, size_t> ipa, xsampa, sampa, espeak;
  std::unordered_map<std::string, size_t> multi;  // index into multi_
  size_t pauseIndex = 0;
};

namespace {

std::string asciiLower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Marks removed before lookup (UTF-8 spellings), with what they record.
enum class Mark { Primary, Secondary, Length };
struct MarkSpelling {
  std::string_view text;
  Mark mark;
};
constexpr std::array<MarkSpelling, 8> kMarks = {{
    {"\u02c8", Mark::Primary},    // ˈ IPA primary stress
    {"'", Mark::Primary},         // espeak, ASCII IPA
    {"\"", Mark::Primary},        // X-SAMPA / SAMPA primary stress
    {"\u02cc", Mark::Secondary},  // ˌ IPA secondary stress
    {"%", Mark::Secondary},       // X-SAMPA secondary stress
    {",", Mark::Secondary},       // espeak secondary stress
    {"\u02d0", Mark::Length},     // ː
    {"\u02d1", Mark::Length},     // ˑ half-long
}};

}  // namespace

const std::vector<std::string>& Inventory::pauseLabels() {
  static const std::vector<std::string> labels = {
      "",  "sil", "sp", "spn", "pau", "<p:>", "<p>", "<sil>", "<sp>",
      "#", "_",   "_:", "_::", "_!",  "_|",   "||",  "_;_",  // espeak-ng pause mnemonics
  };
  return labels;
}

bool Inventory::isPauseLabel(std::string_view symbol) const {
  const std::string lower = asciiLower(text::trim(symbol));
  const auto& labels = pauseLabels();
  return std::find(labels.begin(), labels.end(), lower) != labels.end();
}

StrippedLabel Inventory::strip(std::string_view symbol) {
  StrippedLabel out;
  std::string s(text::trim(symbol));
  // One linear pass per mark (a label may be megabytes long: issue 17). A
  // mark is removed as soon as the kept text ends with it, so a mark formed
  // by a removal is removed too, as repeated find-and-erase would.
  for (const auto& m : kMarks) {
    if (s.find(m.text) == std::string::npos) continue;
    std::string kept;
    kept.reserve(s.size());
    for (char c : s) {
      kept += c;
      if (kept.size() >= m.text.size() && std::string_view(kept).ends_with(m.text)) {
        kept.resize(kept.size() - m.text.size());
        if (m.mark == Mark::Primary) out.primaryStress = true;
        if (m.mark == Mark::Secondary) out.secondaryStress = true;
        if (m.mark == Mark::Length) out.longMark = true;
      }
    }
    s = std::move(kept);
  }
  // ASCII length ':' (X-SAMPA, espeak) only at the end, so "<p:>"-like labels stay intact.
  while (s.size() > 1 && s.back() == ':') {
    s.pop_back();
    out.longMark = true;
  }
  out.core = std::move(s);
  return out;
}

Inventory::Inventory(std::vector<PhoneInfo> phones, std::vector<MultiPhoneAlias> multi)
    : phones_(std::move(phones)), multi_(std::move(multi)) {
  auto tables = std::make_shared<Tables>();
  // First spelling wins inside a scheme, so table order decides duplicates.
  for (size_t i = 0; i < phones_.size(); ++i) {
    PhoneInfo& p = phones_[i];
    if (p.cls == PhoneClass::Pause) tables->pauseIndex = i;
    tables->ipa.emplace(p.ipa, i);
    for (const auto& v : p.ipaVariants) tables->ipa.emplace(v, i);
    for (const auto& v : p.xsampa) tables->xsampa.emplace(v, i);
    for (const auto& v : p.sampa) tables->sampa.emplace(v, i);
    for (const auto& v : p.espeak) tables->espeak.emplace(v, i);
    p.aliases.clear();
    for (const auto* list : {&p.ipaVariants, &p.xsampa, &p.sampa, &p.espeak})
      for (const auto& v : *list)
        if (v != p.ipa && std::find(p.aliases.begin(), p.aliases.end(), v) == p.aliases.end())
          p.aliases.push_back(v);
  }
  for (size_t i = 0; i < multi_.size(); ++i) tables->multi.emplace(multi_[i].spelling, i);
  tables_ = std::move(tables);
}

const PhoneInfo* Inventory::find(std::string_view core, AliasScheme scheme) const {
  const std::string key(core);
  auto in = [&](const std::unordered_map<std::string, size_t>& m) -> const PhoneInfo* {
    auto it = m.find(key);
    return it == m.end() ? nullptr : &phones_[it->second];
  };
  const PhoneInfo* hit = nullptr;
  switch (scheme) {
    case AliasScheme::Ipa:
      return in(tables_->ipa);
    case AliasScheme::XSampa:
      hit = in(tables_->xsampa);
      break;
    case AliasScheme::Sampa:
      hit = in(tables_->sampa);
      break;
    case AliasScheme::Espeak:
      hit = in(tables_->espeak);
      break;
    case AliasScheme::Any:
      for (const auto* m : {&tables_->ipa, &tables_->xsampa, &tables_->sampa, &tables_->espeak})
        if ((hit = in(*m))) return hit;
      return nullptr;
  }
  return hit ? hit : in(tables_->ipa);
}

const PhoneInfo* Inventory::lookup(std::string_view symbol) const {
  return lookup(symbol, AliasScheme::Any);
}

const PhoneInfo* Inventory::lookup(std::string_view symbol, AliasScheme scheme) const {
  if (isPauseLabel(symbol)) return &phones_[tables_->pauseIndex];
  const StrippedLabel s = strip(symbol);
  if (s.core.empty()) return nullptr;  // only marks: not a phone, not a pause
  return find(s.core, scheme);
}

const PhoneInfo* Inventory::byIpa(std::string_view ipa) const {
  auto it = tables_->ipa.find(std::string(ipa));
  return it == tables_->ipa.end() || phones_[it->second].ipa != ipa ? nullptr : &phones_[it->second];
}

std::optional<std::vector<const PhoneInfo*>> Inventory::expand(std::string_view symbol,
                                                               AliasScheme scheme) const {
  if (const PhoneInfo* p = lookup(symbol, scheme)) return std::vector<const PhoneInfo*>{p};
  const StrippedLabel s = strip(symbol);
  const bool multiAllowed = scheme == AliasScheme::Any || scheme == AliasScheme::Espeak;
  auto it = tables_->multi.find(s.core);
  if (it == tables_->multi.end() && !s.core.empty() &&
      (scheme == AliasScheme::Any || scheme == AliasScheme::Ipa))
    return splitIpaDiphthong(s.core);
  if (!multiAllowed || it == tables_->multi.end() || s.core.empty()) return std::nullopt;
  std::vector<const PhoneInfo*> out;
  for (const auto& ipa : multi_[it->second].phones) {
    const PhoneInfo* p = byIpa(ipa);
    if (p) out.push_back(p);
  }
  return out;
}

// An IPA label written as one diphthong, as MFA's dictionaries do ("ew",
// "aj", "ɐ̃w̃"): exactly two IPA phones of the inventory, a vowel and a glide
// in either order. Anything else is not split.
std::optional<std::vector<const PhoneInfo*>> Inventory::splitIpaDiphthong(std::string_view core) const {
  // Two IPA phones are at most a few bytes each (ɐ̃ is 4, j̃ 3): a longer label
  // is no diphthong, and is not searched (labels may be megabytes long: issue 17).
  if (core.size() > 16) return std::nullopt;
  for (size_t cut = 1; cut < core.size(); ++cut) {
    const auto first = tables_->ipa.find(std::string(core.substr(0, cut)));
    const auto second = tables_->ipa.find(std::string(core.substr(cut)));
    if (first == tables_->ipa.end() || second == tables_->ipa.end()) continue;
    const PhoneInfo* a = &phones_[first->second];
    const PhoneInfo* b = &phones_[second->second];
    const bool vowelGlide = a->cls == PhoneClass::Vowel && b->cls == PhoneClass::Glide;
    const bool glideVowel = a->cls == PhoneClass::Glide && b->cls == PhoneClass::Vowel;
    if (vowelGlide || glideVowel) return std::vector<const PhoneInfo*>{a, b};
  }
  return std::nullopt;
}

std::vector<std::string> Inventory::spellings() const {
  std::vector<std::string> out;
  for (const auto& p : phones_) {
    if (p.cls == PhoneClass::Pause) continue;
    out.push_back(p.ipa);
    for (const auto& a : p.aliases) out.push_back(a);
  }
  for (const auto& m : multi_)
    if (!m.phones.empty()) out.push_back(m.spelling);
  out.push_back(kPause);
  return out;
}

namespace {
[[noreturn]] void throwUnknown(const Inventory& inv, std::string_view symbol, const SourceLocation& where) {
  const std::string core = Inventory::strip(symbol).core;
  std::string message = "unknown phone \"" + text::excerpt(symbol) + "\"";
  const auto close = text::closeMatches(core.empty() ? std::string(symbol) : core, inv.spellings(), 3, 2);
  if (!close.empty()) {
    message += "; did you mean ";
    for (size_t i = 0; i < close.size(); ++i) message += (i ? ", \"" : "\"") + close[i] + "\"";
    message += "?";
  }
  message +=
      " (expected an IPA symbol of the Brazilian Portuguese inventory, an X-SAMPA, SAMPA-PT or espeak-ng "
      "alias,"
      " or a pause label; see docs/phonetics.md)";
  throw InputError(where, message);
}
}  // namespace

const PhoneInfo& Inventory::resolve(std::string_view symbol, const SourceLocation& where) const {
  return resolve(symbol, where, AliasScheme::Any);
}

const PhoneInfo& Inventory::resolve(std::string_view symbol, const SourceLocation& where,
                                    AliasScheme scheme) const {
  if (const PhoneInfo* p = lookup(symbol, scheme)) return *p;
  throwUnknown(*this, symbol, where);
}

std::vector<const PhoneInfo*> Inventory::expandOrThrow(std::string_view symbol, const SourceLocation& where,
                                                       AliasScheme scheme) const {
  if (auto phones = expand(symbol, scheme)) return *phones;
  throwUnknown(*this, symbol, where);
}

}  // namespace fala::phonetics
