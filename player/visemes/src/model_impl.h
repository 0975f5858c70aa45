// The private state of a VisemeModel: visemes, homophene groups and the
// context rules read from a data file (format: docs/visemes.md).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fala/visemes/viseme.h"

namespace fala::visemes {

/// The three context classes of a vowel (Table I): front unrounded (i/ɪ),
/// open/central (a/ɐ), rounded (u/ʊ).
enum class VowelClass { I, A, U };

/// "i", "a", "u" (stressed slot) or "ɪ", "ɐ", "ʊ" (unstressed slot).
std::string classLetter(VowelClass c, bool stressedSlot);
std::optional<VowelClass> parseClass(const std::string& letter);

/// A Table II exception: the group's vowel between consonants of two groups.
struct VowelException {
  std::string viseme;
  std::string leftGroup;
  std::string rightGroup;
  std::string note;
};

/// One homophene group (§IV) and how its viseme is chosen.
struct Group {
  std::string name;
  std::string kind;                 ///< "consonantal", "vocalic" or "rest"
  std::vector<std::string> phones;  ///< IPA
  std::string viseme;               ///< the one viseme, when context-independent
  /// Table I row: context key ("#_a", "a_ɐ" …) → viseme; empty when `viseme` is set.
  std::map<std::string, std::string> contexts;
  std::optional<VowelClass> contextClass;  ///< vocalic groups: their class as a context
  std::vector<VowelException> exceptions;  ///< vocalic groups: Table II exceptions
};

struct VisemeModel::Impl {
  std::string name;
  std::string title;
  std::filesystem::path path;
  double restLipGap_mm = 0;
  std::vector<Viseme> visemes;
  std::map<std::string, size_t, std::less<>> visemeIndex;
  std::vector<Group> groups;
  std::map<std::string, size_t, std::less<>> groupOfPhone;  ///< phone → index in groups
  std::set<std::string, std::less<>> neverStressed;
  VowelClass isolatedContext = VowelClass::A;
  std::map<std::string, VowelClass, std::less<>> fixedRightContext;

  const Group* group(std::string_view phone) const;
};

/// The twelve Table I context keys, in the paper's order.
const std::vector<std::string>& corpusContextKeys();

/// Parses and validates a model file (model_loader.cpp).
std::shared_ptr<const VisemeModel::Impl> loadModel(const std::filesystem::path& path);
/// loadModel() of text already in memory; `path` is used in messages.
std::shared_ptr<const VisemeModel::Impl> parseModel(std::string_view text, const std::filesystem::path& path);

}  // namespace fala::visemes
