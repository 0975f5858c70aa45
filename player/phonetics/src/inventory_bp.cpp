// The built-in Brazilian Portuguese phone inventory: IPA symbols, articulatory
// features and the aliases of each spelling scheme.
//
// Sources: IPA chart (2020); Barbosa & Albano (2004), "Brazilian Portuguese",
// JIPA 34(2) for the BP phone set (dental [t d], central [a], reduced
// unstressed [ɪ ɐ ʊ], rhotic variants); Wells, SAMPA for Portuguese (UCL,
// 1995) and X-SAMPA (1995) for the ASCII schemes; the espeak-ng 1.51
// phoneme tables "pt" (which pt-br uses), read from espeak-ng-data/phontab and
// from what espeak-ng emits for BP text (docs/phonetics.md lists both).
#include <utility>

#include "fala/phonetics/inventory.h"
#include "fala/phonetics/phone.h"

namespace fala::phonetics {
namespace {

using L = std::vector<std::string>;

PhoneInfo vowel(std::string ipa, Height h, Backness b, bool rounded, bool nasal, std::string description,
                L variants, L xsampa, L sampa, L espeak) {
  PhoneInfo p;
  p.ipa = std::move(ipa);
  p.cls = PhoneClass::Vowel;
  p.voiced = true;
  p.nasal = nasal;
  p.rounded = rounded;
  p.height = h;
  p.backness = b;
  p.description = std::move(description);
  p.ipaVariants = std::move(variants);
  p.xsampa = std::move(xsampa);
  p.sampa = std::move(sampa);
  p.espeak = std::move(espeak);
  return p;
}

PhoneInfo consonant(std::string ipa, Place place, Manner manner, bool voiced, std::string description,
                    L variants, L xsampa, L sampa, L espeak) {
  PhoneInfo p;
  p.ipa = std::move(ipa);
  p.cls = PhoneClass::Consonant;
  p.place = place;
  p.manner = manner;
  p.voiced = voiced;
  p.nasal = manner == Manner::Nasal;
  p.description = std::move(description);
  p.ipaVariants = std::move(variants);
  p.xsampa = std::move(xsampa);
  p.sampa = std::move(sampa);
  p.espeak = std::move(espeak);
  return p;
}

PhoneInfo glide(std::string ipa, Place place, bool rounded, bool nasal, std::string description, L variants,
                L xsampa, L sampa, L espeak) {
  PhoneInfo p = consonant(std::move(ipa), place, Manner::Approximant, true, std::move(description),
                          std::move(variants), std::move(xsampa), std::move(sampa), std::move(espeak));
  p.cls = PhoneClass::Glide;
  p.nasal = nasal;
  p.rounded = rounded;
  return p;
}

std::vector<PhoneInfo> vowels() {
  using H = Height;
  using B = Backness;
  return {
      vowel("i", H::Close, B::Front, false, false, "close front unrounded vowel", {}, {"i"}, {"i"},
            {"i", "i;"}),
      vowel("e", H::CloseMid, B::Front, false, false, "close-mid front unrounded vowel", {}, {"e"}, {"e"},
            {"e"}),
      vowel("ɛ", H::OpenMid, B::Front, false, false, "open-mid front unrounded vowel", {}, {"E"}, {"E"},
            {"E"}),
      vowel("a", H::Open, B::Central, false, false, "open central unrounded vowel", {}, {"a"}, {"a"}, {"a"}),
      vowel("ɔ", H::OpenMid, B::Back, true, false, "open-mid back rounded vowel", {}, {"O"}, {"O"}, {"O"}),
      vowel("o", H::CloseMid, B::Back, true, false, "close-mid back rounded vowel", {}, {"o"}, {"o"}, {"o"}),
      vowel("u", H::Close, B::Back, true, false, "close back rounded vowel", {}, {"u"}, {"u"}, {"u"}),
      vowel("ɪ", H::NearClose, B::Front, false, false, "near-close front unrounded vowel (unstressed /i e/)",
            {}, {"I"}, {}, {"I", "y"}),
      vowel("ɐ", H::NearOpen, B::Central, false, false, "near-open central vowel (unstressed /a/)", {}, {"6"},
            {"6"}, {"&", "&/"}),
      vowel("ʊ", H::NearClose, B::Back, true, false, "near-close back rounded vowel (unstressed /o u/)", {},
            {"U"}, {}, {"U"}),
      vowel("ĩ", H::Close, B::Front, false, true, "nasalised close front unrounded vowel", {"i\u0303"},
            {"i~"}, {"i~"}, {"i~"}),
      vowel("ẽ", H::CloseMid, B::Front, false, true, "nasalised close-mid front unrounded vowel", {"e\u0303"},
            {"e~"}, {"e~"}, {"e~"}),
      vowel("ɐ̃", H::NearOpen, B::Central, false, true, "nasalised near-open central vowel", {"ã", "a\u0303"},
            {"6~", "a~"}, {"6~"}, {"&~"}),
      vowel("õ", H::CloseMid, B::Back, true, true, "nasalised close-mid back rounded vowel", {"o\u0303"},
            {"o~"}, {"o~"}, {"o~"}),
      vowel("ũ", H::Close, B::Back, true, true, "nasalised close back rounded vowel", {"u\u0303"}, {"u~"},
            {"u~"}, {"u~"}),
  };
}

std::vector<PhoneInfo> glides() {
  return {
      glide("j", Place::Palatal, false, false, "palatal approximant (glide)", {}, {"j"}, {"j"}, {"j"}),
      glide("w", Place::Velar, true, false, "labial-velar approximant (glide; also coda /l/)", {}, {"w"},
            {"w"}, {"w", "w2"}),
      glide("j̃", Place::Palatal, false, true, "nasalised palatal approximant", {}, {"j~"}, {"j~"}, {"j~"}),
      glide("w̃", Place::Velar, true, true, "nasalised labial-velar approximant", {}, {"w~"}, {"w~"}, {"w~"}),
  };
}

std::vector<PhoneInfo> obstruents() {
  using P = Place;
  using M = Manner;
  return {
      consonant("p", P::Bilabial, M::Plosive, false, "voiceless bilabial plosive", {}, {"p"}, {"p"}, {"p"}),
      consonant("b", P::Bilabial, M::Plosive, true, "voiced bilabial plosive", {}, {"b"}, {"b"}, {"b"}),
      consonant("t", P::Dental, M::Plosive, false, "voiceless dental plosive", {}, {"t"}, {"t"}, {"t"}),
      consonant("d", P::Dental, M::Plosive, true, "voiced dental plosive", {}, {"d"}, {"d"}, {"d"}),
      consonant("k", P::Velar, M::Plosive, false, "voiceless velar plosive", {}, {"k"}, {"k"}, {"k"}),
      consonant("g", P::Velar, M::Plosive, true, "voiced velar plosive", {"\u0261"}, {"g"}, {"g"}, {"g"}),
      consonant("f", P::Labiodental, M::Fricative, false, "voiceless labiodental fricative", {}, {"f"}, {"f"},
                {"f"}),
      consonant("v", P::Labiodental, M::Fricative, true, "voiced labiodental fricative", {}, {"v"}, {"v"},
                {"v"}),
      consonant("s", P::Alveolar, M::Fricative, false, "voiceless alveolar fricative", {}, {"s"}, {"s"},
                {"s"}),
      consonant("z", P::Alveolar, M::Fricative, true, "voiced alveolar fricative", {}, {"z"}, {"z"}, {"z"}),
      consonant("ʃ", P::Postalveolar, M::Fricative, false, "voiceless postalveolar fricative", {}, {"S"},
                {"S"}, {"S"}),
      consonant("ʒ", P::Postalveolar, M::Fricative, true, "voiced postalveolar fricative", {}, {"Z"}, {"Z"},
                {"Z"}),
      consonant("tʃ", P::Postalveolar, M::Affricate, false,
                "voiceless postalveolar affricate (/t/ before [i])", {"ʧ", "t\u0361ʃ", "t\u035cʃ"}, {"tS"},
                {"tS"}, {"tS", "tS;"}),
      consonant("dʒ", P::Postalveolar, M::Affricate, true, "voiced postalveolar affricate (/d/ before [i])",
                {"ʤ", "d\u0361ʒ", "d\u035cʒ"}, {"dZ"}, {"dZ"}, {"dZ", "dZ;"}),
  };
}

std::vector<PhoneInfo> sonorantsAndRhotics() {
  using P = Place;
  using M = Manner;
  return {
      consonant("m", P::Bilabial, M::Nasal, true, "bilabial nasal", {}, {"m"}, {"m"}, {"m"}),
      consonant("n", P::Alveolar, M::Nasal, true, "alveolar nasal", {}, {"n"}, {"n"}, {"n"}),
      consonant("ɲ", P::Palatal, M::Nasal, true, "palatal nasal", {}, {"J"}, {"J"}, {"n^", "nj"}),
      consonant("ŋ", P::Velar, M::Nasal, true, "velar nasal (espeak's nasal coda N after a vowel)", {}, {"N"},
                {}, {"N"}),
      consonant("l", P::Alveolar, M::Lateral, true, "alveolar lateral approximant", {}, {"l"}, {"l"}, {"l"}),
      consonant("ʎ", P::Palatal, M::Lateral, true, "palatal lateral approximant", {}, {"L"}, {"L"},
                {"l^", "lj", "L"}),
      consonant("ɫ", P::Alveolar, M::Lateral, true, "velarised alveolar lateral (coda /l/, southern BP)", {},
                {"5"}, {}, {}),
      consonant("ɾ", P::Alveolar, M::Tap, true, "alveolar tap (caro)", {}, {"4"}, {"r"}, {"*"}),
      consonant("r", P::Alveolar, M::Trill, true, "alveolar trill (conservative carro; espeak's r and R)", {},
                {"r"}, {}, {"r", "R"}),
      consonant("ʁ", P::Uvular, M::Fricative, true, "voiced uvular fricative (carro, rato)", {}, {"R"}, {"R"},
                {"x"}),
      consonant("x", P::Velar, M::Fricative, false, "voiceless velar fricative (carro, rato)", {}, {"x"}, {},
                {}),
      consonant("χ", P::Uvular, M::Fricative, false, "voiceless uvular fricative (carro, rato)", {}, {"X"},
                {}, {"X"}),
      consonant("h", P::Glottal, M::Fricative, false, "voiceless glottal fricative (carro, rato; Rio, BH)",
                {}, {"h"}, {}, {"h"}),
      consonant("ɣ", P::Velar, M::Fricative, true,
                "voiced velar fricative (coda /r/ before voiced consonants)", {}, {"G"}, {}, {}),
  };
}

PhoneInfo pause() {
  PhoneInfo p;
  p.ipa = kPause;
  p.cls = PhoneClass::Pause;
  p.description = "pause (silence, short pause, breath)";
  return p;
}

// espeak-ng pt mnemonics naming a diphthong (base2 and pt tables) and the
// modifiers whose time belongs to the neighbouring phone.
std::vector<MultiPhoneAlias> espeakSequences() {
  return {
      {"aU", {"a", "w"}},  {"eU", {"e", "w"}},  {"EU", {"ɛ", "w"}}, {"iU", {"i", "w"}}, {"aI", {"a", "j"}},
      {"eI", {"e", "j"}},  {"EI", {"ɛ", "j"}},  {"oI", {"o", "j"}}, {"OI", {"ɔ", "j"}}, {"uI", {"u", "j"}},
      {"&U~", {"ɐ̃", "w̃"}}, {"oI~", {"õ", "j̃"}}, {"@-", {}},         {";", {}},
  };
}

}  // namespace

const Inventory& Inventory::brazilianPortuguese() {
  static const Inventory inventory = [] {
    std::vector<PhoneInfo> all = vowels();
    using Part = std::vector<PhoneInfo> (*)();
    for (Part part : {&glides, &obstruents, &sonorantsAndRhotics})
      for (auto& p : part()) all.push_back(std::move(p));
    all.push_back(pause());
    return Inventory(std::move(all), espeakSequences());
  }();
  return inventory;
}

}  // namespace fala::phonetics
