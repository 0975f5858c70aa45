// The Brazilian Portuguese inventory: canonical spellings, features, aliases
// per scheme, espeak-ng pt-br mnemonics, stress/length stripping, errors.
#include "fala/phonetics/inventory.h"

#include <map>
#include <set>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/phonetics/phone.h"

namespace fala::phonetics {
namespace {

const Inventory& bp() {
  return Inventory::brazilianPortuguese();
}

std::string ipaOf(std::string_view s, AliasScheme scheme = AliasScheme::Any) {
  const PhoneInfo* p = bp().lookup(s, scheme);
  return p ? p->ipa : "<unknown>";
}

TEST(PhoneticsInventory, HasExactlyTheCanonicalSpellingsOtherModulesUse) {
  const std::set<std::string> expected = {"i", "e", "ɛ", "a", "ɔ", "o", "u", "ɪ", "ɐ", "ʊ",  "ĩ",  "ẽ",
                                          "ɐ̃", "õ", "ũ", "j", "w", "j̃", "w̃", "p", "b", "t",  "d",  "k",
                                          "g", "f", "v", "s", "z", "ʃ", "ʒ", "m", "n", "ɲ",  "ŋ",  "l",
                                          "ʎ", "ɾ", "r", "ʁ", "x", "χ", "h", "ɣ", "ɫ", "tʃ", "dʒ", kPause};
  std::set<std::string> got;
  for (const auto& p : bp().phones()) EXPECT_TRUE(got.insert(p.ipa).second) << "duplicate " << p.ipa;
  EXPECT_EQ(got, expected);
  EXPECT_EQ(bp().phones().back().ipa, kPause);
  // ɐ̃ is ɐ + combining tilde (no precomposed form); ĩ is precomposed U+0129.
  EXPECT_EQ(std::string("ɐ̃"), std::string("\u0250\u0303"));
  EXPECT_EQ(bp().byIpa("\u0129")->ipa, "ĩ");
}

TEST(PhoneticsInventory, FeaturesOfRepresentativePhones) {
  const PhoneInfo* p = bp().byIpa("p");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->cls, PhoneClass::Consonant);
  EXPECT_EQ(p->place, Place::Bilabial);
  EXPECT_EQ(p->manner, Manner::Plosive);
  EXPECT_FALSE(p->voiced);
  const PhoneInfo* u = bp().byIpa("ũ");
  EXPECT_EQ(u->cls, PhoneClass::Vowel);
  EXPECT_TRUE(u->nasal && u->rounded && u->voiced);
  EXPECT_EQ(u->height, Height::Close);
  EXPECT_EQ(u->backness, Backness::Back);
  EXPECT_EQ(bp().byIpa("w")->cls, PhoneClass::Glide);
  EXPECT_TRUE(bp().byIpa("w")->rounded);
  EXPECT_EQ(bp().byIpa("tʃ")->manner, Manner::Affricate);
  EXPECT_EQ(bp().byIpa("ɾ")->manner, Manner::Tap);
  EXPECT_EQ(bp().byIpa("ʁ")->place, Place::Uvular);
  EXPECT_TRUE(bp().byIpa("m")->nasal);
  for (const auto& ph : bp().phones()) EXPECT_FALSE(ph.description.empty()) << ph.ipa;
}

TEST(PhoneticsInventory, IpaVariantsMapToCanonical) {
  const std::map<std::string, std::string> cases = {{"ã", "ɐ̃"},         {"a\u0303", "ɐ̃"}, {"i\u0303", "ĩ"},
                                                    {"e\u0303", "ẽ"},   {"o\u0303", "õ"}, {"u\u0303", "ũ"},
                                                    {"ʧ", "tʃ"},        {"ʤ", "dʒ"},      {"t\u0361ʃ", "tʃ"},
                                                    {"d\u0361ʒ", "dʒ"}, {"\u0261", "g"}};
  for (const auto& [in, out] : cases) EXPECT_EQ(ipaOf(in), out) << in;
}

TEST(PhoneticsInventory, XSampaAliases) {
  const std::map<std::string, std::string> cases = {
      {"E", "ɛ"},  {"O", "ɔ"},  {"I", "ɪ"},  {"6", "ɐ"},  {"U", "ʊ"},  {"i~", "ĩ"},  {"e~", "ẽ"},
      {"6~", "ɐ̃"}, {"a~", "ɐ̃"}, {"o~", "õ"}, {"u~", "ũ"}, {"j~", "j̃"}, {"w~", "w̃"},  {"S", "ʃ"},
      {"Z", "ʒ"},  {"J", "ɲ"},  {"L", "ʎ"},  {"4", "ɾ"},  {"r", "r"},  {"R", "ʁ"},   {"x", "x"},
      {"X", "χ"},  {"h", "h"},  {"G", "ɣ"},  {"5", "ɫ"},  {"N", "ŋ"},  {"tS", "tʃ"}, {"dZ", "dʒ"}};
  for (const auto& [in, out] : cases) EXPECT_EQ(ipaOf(in, AliasScheme::XSampa), out) << in;
}

TEST(PhoneticsInventory, SampaPortugueseAliases) {
  const std::map<std::string, std::string> cases = {{"6", "ɐ"}, {"6~", "ɐ̃"}, {"E", "ɛ"}, {"O", "ɔ"},
                                                    {"S", "ʃ"}, {"Z", "ʒ"},  {"J", "ɲ"}, {"L", "ʎ"},
                                                    {"r", "ɾ"}, {"R", "ʁ"},  {"j~", "j̃"}};
  for (const auto& [in, out] : cases) EXPECT_EQ(ipaOf(in, AliasScheme::Sampa), out) << in;
}

// Every phoneme mnemonic espeak-ng 1.51 emitted for a BP text with
// espeak_TextToPhonemes (pt-br voice, one mnemonic per phoneme; see
// docs/phonetics.md for the text), plus those of the issue (l^ lj n^ nj I).
TEST(PhoneticsInventory, EveryEspeakPtBrMnemonicResolves) {
  const std::map<std::string, std::vector<std::string>> cases = {
      {"a", {"a"}},       {"e", {"e"}},       {"E", {"ɛ"}},       {"i", {"i"}},       {"o", {"o"}},
      {"O", {"ɔ"}},       {"u", {"u"}},       {"&", {"ɐ"}},       {"U", {"ʊ"}},       {"y", {"ɪ"}},
      {"I", {"ɪ"}},       {"&~", {"ɐ̃"}},      {"o~", {"õ"}},      {"u~", {"ũ"}},      {"i~", {"ĩ"}},
      {"e~", {"ẽ"}},      {"j", {"j"}},       {"w", {"w"}},       {"p", {"p"}},       {"b", {"b"}},
      {"t", {"t"}},       {"d", {"d"}},       {"k", {"k"}},       {"g", {"g"}},       {"f", {"f"}},
      {"v", {"v"}},       {"s", {"s"}},       {"z", {"z"}},       {"S", {"ʃ"}},       {"Z", {"ʒ"}},
      {"tS", {"tʃ"}},     {"dZ", {"dʒ"}},     {"m", {"m"}},       {"n", {"n"}},       {"n^", {"ɲ"}},
      {"nj", {"ɲ"}},      {"N", {"ŋ"}},       {"l", {"l"}},       {"l^", {"ʎ"}},      {"lj", {"ʎ"}},
      {"*", {"ɾ"}},       {"r", {"r"}},       {"R", {"r"}},       {"x", {"ʁ"}},       {"aU", {"a", "w"}},
      {"eU", {"e", "w"}}, {"EU", {"ɛ", "w"}}, {"iU", {"i", "w"}}, {"aI", {"a", "j"}}, {"eI", {"e", "j"}},
      {"EI", {"ɛ", "j"}}, {"oI", {"o", "j"}}, {"OI", {"ɔ", "j"}}, {"uI", {"u", "j"}}, {"&U~", {"ɐ̃", "w̃"}},
      {"@-", {}},         {";", {}},          {"'a", {"a"}},      {",i", {"i"}},      {"a:", {"a"}}};
  for (const auto& [in, out] : cases) {
    const auto got = bp().expand(in, AliasScheme::Espeak);
    ASSERT_TRUE(got.has_value()) << in;
    std::vector<std::string> ipa;
    for (const auto* p : *got) ipa.push_back(p->ipa);
    EXPECT_EQ(ipa, out) << in;
  }
}

TEST(PhoneticsInventory, AmbiguousAliasesFollowTheDocumentedPrecedence) {
  // Any: IPA > X-SAMPA > SAMPA-PT > espeak.
  EXPECT_EQ(ipaOf("x"), "x");
  EXPECT_EQ(ipaOf("x", AliasScheme::Espeak), "ʁ");
  EXPECT_EQ(ipaOf("R"), "ʁ");
  EXPECT_EQ(ipaOf("R", AliasScheme::Espeak), "r");
  EXPECT_EQ(ipaOf("r"), "r");
  EXPECT_EQ(ipaOf("r", AliasScheme::Sampa), "ɾ");
  // Espeak-only spellings still resolve under Any.
  EXPECT_EQ(ipaOf("&"), "ɐ");
  EXPECT_EQ(ipaOf("*"), "ɾ");
  EXPECT_EQ(ipaOf("l^"), "ʎ");
  // A named scheme falls back to IPA, never to another scheme's alias.
  EXPECT_EQ(ipaOf("ʃ", AliasScheme::Sampa), "ʃ");
  EXPECT_EQ(ipaOf("*", AliasScheme::XSampa), "<unknown>");
}

TEST(PhoneticsInventory, StressAndLengthMarksAreStrippedAndRecorded) {
  for (std::string s : {"ˈa", "'a", "\"a", "ˌa", "%a", "aː", "a:", "ˈaː"}) EXPECT_EQ(ipaOf(s), "a") << s;
  EXPECT_TRUE(Inventory::strip("ˈa").primaryStress);
  EXPECT_TRUE(Inventory::strip("\"a").primaryStress);
  EXPECT_FALSE(Inventory::strip("ˌa").primaryStress);
  EXPECT_TRUE(Inventory::strip("ˌa").secondaryStress);
  EXPECT_TRUE(Inventory::strip("aː").longMark);
  EXPECT_EQ(ipaOf("ˈ"), "<unknown>");  // a mark alone is neither a phone nor a pause
}

TEST(PhoneticsInventory, PauseLabels) {
  for (std::string s : {"", "sil", "SIL", "sp", "spn", "<p:>", "#", "_", "pau", "<sil>", " sil "})
    EXPECT_EQ(ipaOf(s), kPause) << "[" << s << "]";
  EXPECT_FALSE(bp().isPauseLabel("a"));
  EXPECT_EQ(bp().lookup("sil")->cls, PhoneClass::Pause);
}

TEST(PhoneticsInventory, EveryListedAliasResolvesInItsScheme) {
  for (const auto& p : bp().phones()) {
    for (const auto& a : p.ipaVariants) EXPECT_EQ(ipaOf(a, AliasScheme::Ipa), p.ipa) << a;
    for (const auto& a : p.xsampa) EXPECT_EQ(ipaOf(a, AliasScheme::XSampa), p.ipa) << a;
    for (const auto& a : p.sampa) EXPECT_EQ(ipaOf(a, AliasScheme::Sampa), p.ipa) << a;
    for (const auto& a : p.espeak) EXPECT_EQ(ipaOf(a, AliasScheme::Espeak), p.ipa) << a;
    EXPECT_EQ(ipaOf(p.ipa), p.ipa);
  }
}

TEST(PhoneticsInventory, UnknownPhoneNamesPlaceSymbolAndCloseMatches) {
  try {
    bp().resolve("tSS", {"words.lab", 7});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("words.lab:7"), std::string::npos) << what;
    EXPECT_NE(what.find("\"tSS\""), std::string::npos) << what;
    EXPECT_NE(what.find("\"tS\""), std::string::npos) << what;
  }
  EXPECT_THROW(bp().expandOrThrow("qq", {"f", 1}), InputError);
}

}  // namespace
}  // namespace fala::phonetics
