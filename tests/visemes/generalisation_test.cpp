// The generalisation rules (docs/visemes.md): phone sequences beyond the
// corpus, each case with the reason it must give its viseme.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/visemes/viseme.h"

#include "viseme_test_util.h"

namespace fala::visemes {
namespace {

using test::phones;

struct Case {
  const char* sequence;
  size_t index;  ///< the phone under test
  const char* viseme;
  const char* context;  ///< expected Table I context ("" for vowels and rest)
  const char* reason;
};

const std::vector<Case> kCases = {
    // Clusters: looked through to the nearest vowel on each side.
    {"sil p ɾ ˈa t ɐ sil", 1, "p1", "#_a", "cluster [pɾ]: p looks through ɾ to [a], after a pause"},
    {"sil p ɾ ˈa t ɐ sil", 2, "r1", "#_a", "cluster [pɾ]: ɾ looks back through p to the pause"},
    {"sil p ɾ ˈu t ʊ sil", 1, "p2", "#_u", "rounding of [u] anticipated through the cluster"},
    {"sil ˈu s t ɐ sil", 2, "s2", "u_ɐ", "medial cluster [st]: s between [u] and [ɐ] (through t)"},
    {"sil ˈu s t ɐ sil", 3, "t1", "u_ɐ", "medial cluster [st]: t looks back through s to [u]"},
    // Glides count as vowels for their neighbours.
    {"sil ˈa j t ɐ sil", 3, "t1", "i_ɐ", "[j] is the nearest vowel on the left: i class (not a_ɐ → t2)"},
    {"sil ˈe w p ɪ sil", 3, "p2", "u_ɪ", "[w] is the nearest vowel on the left: u class rounds [p]"},
    {"sil ˈa j sil", 2, "ɪ", "", "glide [j]: viseme of the reduced [ɪ]"},
    {"sil ˈa w sil", 2, "ʊ", "", "glide [w] (also coda /l/ vocalised): viseme of [ʊ]"},
    {"sil m ˈɐ̃ j̃ sil", 3, "ɪ", "", "nasal glide [j̃] as [j]"},
    {"sil k ˈɐ̃ w̃ sil", 3, "ʊ", "", "nasal glide [w̃] as [w]"},
    // Nasal vowels as their oral ones (Table II groups).
    {"sil p ˈĩ sil", 2, "i1", "", "[ĩ] in <i> (Table II)"},
    {"sil p ˈẽ sil", 2, "ɐ", "", "[ẽ] in <ɐ> (Table II)"},
    {"sil p ˈɐ̃ sil", 2, "a", "", "[ɐ̃] in <a> (Table II)"},
    {"sil p ˈõ sil", 2, "u", "", "[õ] in <u> (Table II)"},
    {"sil p ˈũ sil", 2, "u", "", "[ũ] in <u> (Table II)"},
    {"sil p ˈũ sil", 1, "p2", "#_u", "[ũ] as a context rounds like [u]"},
    {"sil t ˈɐ̃ sil", 1, "t2", "#_a", "[ɐ̃] as a context opens the jaw like [a]"},
    // [e ɛ o ɔ]: Table II groups, and as contexts their group's class.
    {"sil p ˈe sil", 2, "ɐ", "", "[e] in <ɐ> (Table II)"},
    {"sil p ˈɛ sil", 2, "a", "", "[ɛ] in <a> (Table II)"},
    {"sil p ˈo sil", 2, "u", "", "[o] in <u> (Table II)"},
    {"sil p ˈɔ sil", 2, "ɐ", "", "[ɔ] in <ɐ> (Table II)"},
    {"sil p ˈo sil", 1, "p2", "#_u", "[o] is rounded: u class"},
    {"sil t ˈɛ sil", 1, "t2", "#_a", "[ɛ] is open: a class"},
    {"sil k ˈɔ sil", 1, "k2", "#_a", "[ɔ] looks like [ɐ] (Table II): a class"},
    {"sil ˈo t ɐ sil", 2, "t1", "u_ɐ", "[o] on the left: u class"},
    // Affricates [tʃ dʒ]: the ʃ visemes.
    {"sil tʃ ˈi sil", 1, "ʃ1", "#_i", "affricate [tʃ]: its postalveolar release carries ʃ's protrusion"},
    {"sil dʒ ˈu sil", 1, "ʃ2", "#_u", "affricate [dʒ] before [u]: rounded ʃ variant"},
    {"sil tʃ ˈi tʃ ɪ sil", 2, "i2", "", "[i] between two ʃ-group affricates is Table II's [ʃiʃ]"},
    {"sil n ˈi d ɪ sil", 2, "i2", "", "[i] between two t-group consonants is Table II's [tit]"},
    {"sil t ˈi ʃ ɪ sil", 2, "i1", "", "[tiʃ] is neither [tit] nor [ʃiʃ]"},
    {"sil ˈa t i sil", 3, "i1", "", "<i2> needs a consonant on both sides"},
    // Coda: no vowel to the right → the left vowel on both sides.
    {"sil m ˈa s sil", 3, "s1", "a_ɐ", "coda [s] after [a]"},
    {"sil l ˈu s sil", 3, "s2", "u_ʊ", "coda [s] after [u]: rounding carried over"},
    {"sil m ˈa ɾ sil", 3, "r1", "a_ɐ", "coda rhotic after [a]"},
    {"p ˈu ɾ", 2, "r2", "u_ʊ", "coda at the utterance end after [u]"},
    {"sil p ˈa s t sil", 4, "t2", "a_ɐ", "coda cluster [st]: t looks left through s to [a]"},
    // A pause (or the utterance edge) is the word-initial context.
    {"ˈa sil p ˈu sil", 2, "p2", "#_u", "after a pause, even with a vowel before it"},
    {"t ˈa", 0, "t2", "#_a", "utterance start is word-initial"},
    {"sil s sil", 1, "s1", "#_a", "no vowel on either side: word-initial before the neutral [a]"},
    // Stress: onset of a stressed syllable after an unstressed vowel is word-initial-like.
    {"sil u k ˈa sil", 2, "k2", "#_a", "stressed [a] after unstressed [u]: like the corpus's [ka]"},
    {"sil ˈu k a sil", 2, "k1", "u_ɐ", "stressed [u] then unstressed [a]: medial [ukɐ]"},
    {"sil u ˈk a sil", 2, "k2", "#_a", "IPA-style mark at the syllable start ([ˈka]) stresses its vowel"},
    {"sil u ˈk ɾ a sil", 2, "k2", "#_a", "the mark on the first consonant of the onset [kɾ]"},
    {"sil ˈu k ˈa sil", 2, "k1", "u_ɐ", "both vowels stressed: medial"},
    {"sil f a l ʊ t a p ɐ sil", 5, "t2", "#_a",
     "no stress marks: [ʊ] is reduced, [a] full → onset of a stressed syllable"},
    {"sil a t a sil", 2, "t2", "a_ɐ", "no stress marks, two full vowels: medial"},
    // Rhotic variants: all use the r visemes.
    {"sil x ˈa sil", 1, "r1", "#_a", "velar fricative [x]"},
    {"sil χ ˈi sil", 1, "r1", "#_i", "uvular fricative [χ]"},
    {"sil h ˈu sil", 1, "r2", "#_u", "glottal [h] before [u]"},
    {"sil ˈa r ʊ sil", 2, "r2", "a_ʊ", "trill [r] before [ʊ]"},
    {"sil ˈa ɣ ɐ sil", 2, "r1", "a_ɐ", "voiced velar fricative [ɣ]"},
    // Velarised [ɫ]: as [l] with an unstressed [ʊ] after it.
    {"sil m ˈi ɫ sil", 3, "l4", "i_ʊ", "[ɫ] after [i]: its rounding acts as a following [ʊ]"},
    {"sil s ˈu ɫ sil", 3, "l4", "u_ʊ", "[ɫ] after [u]"},
    {"sil s ˈa ɫ sil", 3, "l1", "a_ʊ", "[ɫ] after [a]: Table I puts [alʊ] in l1"},
    {"sil s ˈa ɫ t ɐ sil", 3, "l1", "a_ʊ", "[ɫ] keeps its fixed right context before a consonant"},
    // Pause.
    {"sil ˈa sil", 0, "rest", "", "pause: rest"},
};

TEST(Generalisation, EveryCaseGivesItsViseme) {
  const VisemeModel cdv = VisemeModel::builtin("cdv");
  for (const Case& c : kCases) {
    const auto ph = phones(c.sequence);
    ASSERT_LT(c.index, ph.size()) << c.sequence;
    const VisemeModel::Choice got = cdv.choose(ph, c.index);
    EXPECT_EQ(got.viseme, c.viseme) << "[" << ph[c.index].ipa << "] in \"" << c.sequence << "\" (" << c.reason
                                    << "); rule: " << got.rule;
    EXPECT_EQ(got.context, c.context) << c.sequence << " — " << c.reason;
    EXPECT_FALSE(got.rule.empty());
  }
}

TEST(Generalisation, RulesSayWhy) {
  const VisemeModel cdv = VisemeModel::builtin("cdv");
  EXPECT_NE(cdv.choose(phones("sil p ɾ ˈa sil"), 1).rule.find("cluster [ɾ]"), std::string::npos);
  EXPECT_NE(cdv.choose(phones("sil m ˈa s sil"), 3).rule.find("coda"), std::string::npos);
  EXPECT_NE(cdv.choose(phones("sil p ˈa sil"), 1).rule.find("after a pause"), std::string::npos);
  EXPECT_NE(cdv.choose(phones("sil ˈa p ɐ sil"), 2).rule.find("context [a_ɐ] in Table I"), std::string::npos);
  EXPECT_NE(cdv.choose(phones("sil t ˈi t ɪ sil"), 2).rule.find("Table II"), std::string::npos);
}

TEST(Generalisation, UnknownPhoneIsAnInputErrorNamingIt) {
  const VisemeModel cdv = VisemeModel::builtin("cdv");
  const auto ph = phones("sil ˈa θ a sil");
  try {
    cdv.choose(ph, 2);
    FAIL() << "no error for [θ]";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "θ");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(e.message().find("[θ]"), std::string::npos) << e.what();
  }
  // Its neighbours are still chosen: unknown phones are skipped by the scan.
  EXPECT_EQ(cdv.choose(ph, 3).viseme, "a");
}

}  // namespace
}  // namespace fala::visemes
