// The Brazilian Portuguese phone inventory with articulatory features and the
// aliases accepted at the edges (X-SAMPA, SAMPA-PT, espeak-ng pt-br).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "fala/core/error.h"

namespace fala::phonetics {

enum class PhoneClass { Vowel, Consonant, Glide, Pause };
enum class Place { None, Bilabial, Labiodental, Dental, Alveolar, Postalveolar, Palatal, Velar, Uvular, Glottal };
enum class Manner { None, Plosive, Nasal, Fricative, Affricate, Lateral, Tap, Trill, Approximant };
enum class Height { None, Close, NearClose, CloseMid, OpenMid, NearOpen, Open };
enum class Backness { None, Front, Central, Back };

/// What fala knows about one phone.
struct PhoneInfo {
  std::string ipa;  ///< canonical symbol
  PhoneClass cls = PhoneClass::Consonant;
  Place place = Place::None;
  Manner manner = Manner::None;
  bool voiced = false;
  bool nasal = false;    ///< nasal consonant or nasalised vowel
  bool rounded = false;  ///< vowels and glides
  Height height = Height::None;
  Backness backness = Backness::None;
  std::string description;            ///< e.g. "voiceless bilabial plosive"
  std::vector<std::string> aliases;   ///< accepted non-IPA spellings
};

class Inventory {
 public:
  /// The built-in Brazilian Portuguese inventory.
  static const Inventory& brazilianPortuguese();

  /// The phone for an IPA symbol or alias (stress marks ˈ ˌ ' and length ː
  /// stripped first); nullptr when unknown. Pause labels give the kPause entry.
  const PhoneInfo* lookup(std::string_view symbol) const;

  /// As lookup(), but throws InputError at `where` naming the symbol and its
  /// close matches when unknown.
  const PhoneInfo& resolve(std::string_view symbol, const SourceLocation& where) const;

  /// True for `sil`, `sp`, `spn`, `<p:>`, `#`, `_`, `""`, `pau`, `<sil>` …
  bool isPauseLabel(std::string_view symbol) const;

  /// Every phone, pause last.
  const std::vector<PhoneInfo>& phones() const { return phones_; }

  /// All accepted spellings (IPA and aliases), for close-match suggestions.
  std::vector<std::string> spellings() const;

  explicit Inventory(std::vector<PhoneInfo> phones);

 private:
  std::vector<PhoneInfo> phones_;
};

}  // namespace fala::phonetics
