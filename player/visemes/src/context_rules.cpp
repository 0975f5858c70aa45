// The phone → context-dependent viseme rules (§IV, Tables I–II, and the
// generalisation rules of docs/visemes.md). All tables come from the model's
// data file; this file only says how a phone's neighbours select an entry.
#include "context_rules.h"

#include <algorithm>
#include <optional>
#include <string>

#include "fala/core/error.h"
#include "fala/core/text.h"

namespace fala::visemes {
namespace {

using phonetics::Phone;

/// The nearest vowel (or glide) on one side of a consonant, looking through
/// consonant clusters and stopping at a pause or the utterance edge.
struct Neighbour {
  const Phone* vowel = nullptr;
  size_t index = 0;  ///< of the vowel in the sequence
  const Group* group = nullptr;
  std::vector<std::string> skipped;  ///< consonants looked through, nearest first
  bool pause = false;                ///< stopped at a pause (else at the edge or a vowel)
};

Neighbour scan(const VisemeModel::Impl& m, const std::vector<Phone>& phones, size_t i, int step) {
  Neighbour n;
  for (long j = static_cast<long>(i) + step; j >= 0 && j < static_cast<long>(phones.size()); j += step) {
    const Group* g = m.group(phones[j].ipa);
    if (!g) continue;  // unknown phones are reported when they are chosen themselves
    if (g->kind == "rest") {
      n.pause = true;
      return n;
    }
    if (g->kind == "vocalic") {
      n.vowel = &phones[j];
      n.index = static_cast<size_t>(j);
      n.group = g;
      return n;
    }
    n.skipped.push_back(phones[j].ipa);
  }
  return n;
}

/// Whether the vowel phones[j] is stressed. With marks, the mark may sit on
/// the vowel or, as IPA writes it, at the start of its syllable: on any
/// consonant of the onset run before it. Without marks, by vowel quality.
bool isStressed(const VisemeModel::Impl& m, const std::vector<Phone>& phones, size_t j, bool marks) {
  if (!marks) return !m.neverStressed.count(phones[j].ipa);
  if (phones[j].stressed) return true;
  for (size_t k = j; k-- > 0;) {
    const Group* g = m.group(phones[k].ipa);
    if (g && g->kind != "consonantal") return false;
    if (phones[k].stressed) return true;
  }
  return false;
}

std::string describe(const Neighbour& n, const char* side) {
  std::string s;
  if (!n.skipped.empty()) {
    std::vector<std::string> c(n.skipped);
    if (side[0] == 'l') std::reverse(c.begin(), c.end());
    s += "; cluster [" + text::join(c, "") + "] looked through on the " + side;
  }
  return s;
}

VisemeModel::Choice lookup(const Group& g, const std::string& key, std::string why) {
  return {g.contexts.at(key), "context [" + key + "] in Table I (" + why + ")", key};
}

VisemeModel::Choice chooseConsonant(const VisemeModel::Impl& m, const Group& g,
                                    const std::vector<Phone>& phones, size_t i, bool marks) {
  const std::string& ipa = phones[i].ipa;
  if (!g.viseme.empty()) return {g.viseme, "context-independent: group " + g.name + " → " + g.viseme, ""};
  const Neighbour left = scan(m, phones, i, -1);
  const Neighbour right = scan(m, phones, i, +1);
  // The class of the right context, when there is one (a vowel, or the phone's own fixed one).
  bool hasRight = right.vowel != nullptr;
  VowelClass rightClass = hasRight ? *right.group->contextClass : VowelClass::A;
  std::string rightWhy = hasRight ? "right [" + right.vowel->ipa + "]" : "";
  bool rightStressed = hasRight && isStressed(m, phones, right.index, marks);
  const auto fixed = m.fixedRightContext.find(ipa);
  if (fixed != m.fixedRightContext.end()) {
    hasRight = true;
    rightClass = fixed->second;
    rightStressed = false;
    rightWhy =
        "[" + ipa + "]'s own rounding as an unstressed right [" + classLetter(fixed->second, false) + "]";
  }
  const std::string extra = describe(left, "left") +
                            (fixed == m.fixedRightContext.end() ? describe(right, "right") : std::string());
  if (!left.vowel && !hasRight) {
    return lookup(g, "#_" + classLetter(m.isolatedContext, true),
                  "no vowel on either side: word-initial before the neutral [" +
                      classLetter(m.isolatedContext, true) + "]" + extra);
  }
  if (!left.vowel) {
    const std::string edge = left.pause ? "after a pause" : "at the utterance start";
    return lookup(
        g, "#_" + classLetter(rightClass, true),
        "word-initial context: " + edge + ", " + rightWhy + " as " + classLetter(rightClass, true) + extra);
  }
  const VowelClass lc = *left.group->contextClass;
  const std::string leftWhy = "left [" + left.vowel->ipa + "] as " + classLetter(lc, true);
  if (!hasRight) {
    return lookup(g, classLetter(lc, true) + "_" + classLetter(lc, false),
                  "coda: no vowel to the right (" + std::string(right.pause ? "pause" : "utterance end") +
                      "), " + leftWhy + " on both sides" + extra);
  }
  if (rightStressed && !isStressed(m, phones, left.index, marks)) {
    return lookup(
        g, "#_" + classLetter(rightClass, true),
        "onset of a stressed syllable after an unstressed vowel, like the corpus's word-initial C1: " +
            rightWhy + " as " + classLetter(rightClass, true) + extra);
  }
  return lookup(g, classLetter(lc, true) + "_" + classLetter(rightClass, false),
                leftWhy + ", " + rightWhy + " as " + classLetter(rightClass, false) + extra);
}

VisemeModel::Choice chooseVowel(const VisemeModel::Impl& m, const Group& g, const std::vector<Phone>& phones,
                                size_t i) {
  const Group* prev = i > 0 ? m.group(phones[i - 1].ipa) : nullptr;
  const Group* next = i + 1 < phones.size() ? m.group(phones[i + 1].ipa) : nullptr;
  for (const VowelException& x : g.exceptions) {
    if (prev && next && prev->name == x.leftGroup && next->name == x.rightGroup)
      return {x.viseme,
              "Table II: [" + phones[i].ipa + "] between the " + x.leftGroup + " and " + x.rightGroup +
                  " groups" + (x.note.empty() ? "" : " (" + x.note + ")"),
              ""};
  }
  return {g.viseme,
          "Table II: [" + phones[i].ipa + "] in group [" + text::join(g.phones, " ") + "] → " + g.viseme, ""};
}

}  // namespace

std::string classLetter(VowelClass c, bool stressedSlot) {
  switch (c) {
    case VowelClass::I:
      return stressedSlot ? "i" : "ɪ";
    case VowelClass::A:
      return stressedSlot ? "a" : "ɐ";
    case VowelClass::U:
      return stressedSlot ? "u" : "ʊ";
  }
  return "?";
}

std::optional<VowelClass> parseClass(const std::string& letter) {
  if (letter == "i") return VowelClass::I;
  if (letter == "a") return VowelClass::A;
  if (letter == "u") return VowelClass::U;
  return std::nullopt;
}

const std::vector<std::string>& corpusContextKeys() {
  static const std::vector<std::string> keys = {"#_i", "#_a", "#_u", "i_ɪ", "i_ɐ", "i_ʊ",
                                                "a_ɪ", "a_ɐ", "a_ʊ", "u_ɪ", "u_ɐ", "u_ʊ"};
  return keys;
}

bool hasStressMarks(const std::vector<Phone>& phones) {
  return std::any_of(phones.begin(), phones.end(), [](const Phone& p) { return p.stressed; });
}

VisemeModel::Choice chooseViseme(const VisemeModel::Impl& m, const std::vector<Phone>& phones, size_t i,
                                 bool marks, const std::string& sourceFile) {
  if (i >= phones.size())
    throw InputError({sourceFile, 0, "phones"}, "phone index " + std::to_string(i) + " out of range");
  const Phone& ph = phones[i];
  const Group* g = m.group(ph.ipa);
  if (!g) {
    std::vector<std::string> known;
    for (const auto& [p, gi] : m.groupOfPhone) known.push_back(p);
    const auto close = text::closeMatches(ph.ipa, known);
    throw InputError({sourceFile, ph.sourceLine, ph.ipa},
                     "phone [" + ph.ipa + "] has no viseme in model '" + m.name + "' (" + m.path.string() +
                         ")" + (close.empty() ? std::string() : "; close: " + text::join(close, " ")));
  }
  if (g->kind == "rest") return {g->viseme, "pause: rest posture", ""};
  if (g->kind == "vocalic") return chooseVowel(m, *g, phones, i);
  return chooseConsonant(m, *g, phones, i, marks);
}

}  // namespace fala::visemes
