// The Brazilian Portuguese phone inventory with articulatory features and the
// aliases accepted at the edges (X-SAMPA, SAMPA-PT, espeak-ng pt-br).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fala/core/error.h"

namespace fala::phonetics {

enum class PhoneClass { Vowel, Consonant, Glide, Pause };
enum class Place {
  None,
  Bilabial,
  Labiodental,
  Dental,
  Alveolar,
  Postalveolar,
  Palatal,
  Velar,
  Uvular,
  Glottal
};
enum class Manner { None, Plosive, Nasal, Fricative, Affricate, Lateral, Tap, Trill, Approximant };
enum class Height { None, Close, NearClose, CloseMid, OpenMid, NearOpen, Open };
enum class Backness { None, Front, Central, Back };

/// The spelling conventions accepted at the edges. `Any` tries them in the
/// precedence IPA > X-SAMPA > SAMPA-PT > espeak-ng, which decides the few
/// spellings that differ between schemes ("x": IPA [x], espeak [ʁ]; "r": IPA
/// and X-SAMPA trill [r], SAMPA-PT tap [ɾ]; "R": X-SAMPA/SAMPA [ʁ], espeak [r]).
/// A named scheme looks in its own table first, then in the IPA spellings.
enum class AliasScheme { Any, Ipa, XSampa, Sampa, Espeak };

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
  std::string description;               ///< e.g. "voiceless bilabial plosive"
  std::vector<std::string> aliases;      ///< every accepted spelling but `ipa` (union of the lists below)
  std::vector<std::string> ipaVariants;  ///< decomposed / ligature / tie-bar IPA spellings
  std::vector<std::string> xsampa;       ///< X-SAMPA
  std::vector<std::string> sampa;        ///< SAMPA for Portuguese (Wells)
  std::vector<std::string> espeak;       ///< espeak-ng pt / pt-br phoneme mnemonics
};

/// One espeak-ng mnemonic that spells several phones (or none).
struct MultiPhoneAlias {
  std::string spelling;             ///< e.g. "eI"
  std::vector<std::string> phones;  ///< canonical IPA, e.g. {"e", "j"}; empty = absorbed
  AliasScheme scheme = AliasScheme::Espeak;
};

/// A label with its stress and length marks removed (see Inventory::lookup).
struct StrippedLabel {
  std::string core;  ///< what is looked up
  bool primaryStress = false;
  bool secondaryStress = false;
  bool longMark = false;
};

class Inventory {
 public:
  /// The built-in Brazilian Portuguese inventory.
  static const Inventory& brazilianPortuguese();

  /// The phone for an IPA symbol or alias (stress marks ˈ ˌ ' and length ː
  /// stripped first); nullptr when unknown. Pause labels give the kPause entry.
  const PhoneInfo* lookup(std::string_view symbol) const;
  const PhoneInfo* lookup(std::string_view symbol, AliasScheme scheme) const;

  /// As lookup(), but throws InputError at `where` naming the symbol and its
  /// close matches when unknown.
  const PhoneInfo& resolve(std::string_view symbol, const SourceLocation& where) const;
  const PhoneInfo& resolve(std::string_view symbol, const SourceLocation& where, AliasScheme scheme) const;

  /// The phones one label spells. Usually one; espeak-ng's diphthong
  /// mnemonics give two (eI → e j, &U~ → ɐ̃ w̃, …); espeak's modifier
  /// mnemonics `@-` (epenthetic vowel after a coda tap) and `;` give none:
  /// their time belongs to the neighbouring phone. nullopt when unknown.
  std::optional<std::vector<const PhoneInfo*>> expand(std::string_view symbol,
                                                      AliasScheme scheme = AliasScheme::Any) const;
  /// As expand(), throwing InputError (symbol and close matches) when unknown.
  std::vector<const PhoneInfo*> expandOrThrow(std::string_view symbol, const SourceLocation& where,
                                              AliasScheme scheme = AliasScheme::Any) const;

  /// Stress marks (ˈ ˌ ' " % and espeak's ,) and length marks (ː ˑ :) removed.
  static StrippedLabel strip(std::string_view symbol);

  /// The phone with this canonical IPA symbol (nullptr when none).
  const PhoneInfo* byIpa(std::string_view ipa) const;

  /// True for `sil`, `sp`, `spn`, `<p:>`, `#`, `_`, `""`, `pau`, `<sil>` …
  /// Letters are compared case-insensitively ("SIL" is a pause).
  bool isPauseLabel(std::string_view symbol) const;
  /// The pause labels, lowercase (the empty label included).
  static const std::vector<std::string>& pauseLabels();

  /// Every phone, pause last.
  const std::vector<PhoneInfo>& phones() const { return phones_; }

  /// All accepted spellings (IPA and aliases), for close-match suggestions.
  std::vector<std::string> spellings() const;

  /// Multi-phone aliases, for documentation and tests.
  const std::vector<MultiPhoneAlias>& multiPhoneAliases() const { return multi_; }

  explicit Inventory(std::vector<PhoneInfo> phones, std::vector<MultiPhoneAlias> multi = {});

 private:
  struct Tables;  // spelling → phone index, one map per scheme
  const PhoneInfo* find(std::string_view core, AliasScheme scheme) const;
  std::optional<std::vector<const PhoneInfo*>> splitIpaDiphthong(std::string_view core) const;
  std::vector<PhoneInfo> phones_;
  std::vector<MultiPhoneAlias> multi_;
  std::shared_ptr<const Tables> tables_;
};

}  // namespace fala::phonetics
