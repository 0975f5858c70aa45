// Table I and Table II of the paper (§IV), written out here independently of
// data/visemes/cdv.toml: every one of the 9 × 12 corpus contexts must give the
// paper's viseme (as reconstructed in docs/visemes.md), and the vowels of the
// corpus logatomes their Table II viseme.
#include <array>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fala/visemes/viseme.h"

#include "viseme_test_util.h"

namespace fala::visemes {
namespace {

using test::phones;

// Column order: word-initial [C i] [C a] [C u], then medial [i C ɪ] [i C ɐ]
// [i C ʊ] [a C ɪ] [a C ɐ] [a C ʊ] [u C ɪ] [u C ɐ] [u C ʊ].
struct Row {
  std::string initial;  ///< C1 of the logatome ('C V1 C V2); [ʁ] for the rhotic
  std::string medial;   ///< C2; [ɾ] for the rhotic
  std::array<const char*, 12> visemes;
};

const std::vector<Row> kTableI = {
    {"p", "p", {"p1", "p1", "p2", "p1", "p1", "p1", "p1", "p1", "p1", "p2", "p1", "p2"}},
    {"f", "f", {"f1", "f1", "f2", "f1", "f1", "f1", "f1", "f1", "f2", "f2", "f2", "f2"}},
    {"t", "t", {"t1", "t2", "t1", "t1", "t1", "t1", "t1", "t2", "t1", "t1", "t1", "t1"}},
    {"s", "s", {"s1", "s1", "s2", "s1", "s1", "s2", "s1", "s1", "s2", "s2", "s2", "s2"}},
    {"l", "l", {"l1", "l2", "l3", "l1", "l2", "l4", "l2", "l2", "l1", "l1", "l1", "l4"}},
    {"ʃ", "ʃ", {"ʃ1", "ʃ1", "ʃ2", "ʃ1", "ʃ1", "ʃ1", "ʃ1", "ʃ1", "ʃ1", "ʃ1", "ʃ1", "ʃ2"}},
    {"ʎ", "ʎ", {"ʎ1", "ʎ1", "ʎ2", "ʎ1", "ʎ1", "ʎ3", "ʎ1", "ʎ1", "ʎ3", "ʎ2", "ʎ2", "ʎ3"}},
    {"k", "k", {"k1", "k2", "k3", "k1", "k1", "k3", "k1", "k2", "k3", "k1", "k1", "k3"}},
    {"ʁ", "ɾ", {"r1", "r1", "r2", "r1", "r1", "r2", "r1", "r1", "r2", "r1", "r2", "r2"}},
};

const std::array<const char*, 3> kV1 = {"i", "a", "u"};
const std::array<const char*, 3> kV2 = {"ɪ", "ɐ", "ʊ"};

/// The logatome 'C1 V1 C2 V2 between pauses, optionally with stress marks.
std::vector<phonetics::Phone> logatome(const Row& r, const std::string& v1, const std::string& v2,
                                       bool marks) {
  return phones("sil " + r.initial + " " + (marks ? "ˈ" : "") + v1 + " " + r.medial + " " + v2 + " sil");
}

class CorpusContexts : public ::testing::TestWithParam<bool> {
 protected:
  VisemeModel cdv = VisemeModel::builtin("cdv");
};

TEST_P(CorpusContexts, EveryTableIContextGivesThePapersViseme) {
  for (const Row& r : kTableI) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        const auto ph = logatome(r, kV1[a], kV2[b], GetParam());
        const std::string word = r.initial + kV1[a] + r.medial + kV2[b];
        EXPECT_EQ(cdv.choose(ph, 1).viseme, r.visemes[a]) << "[" << r.initial << kV1[a] << "] in " << word;
        EXPECT_EQ(cdv.choose(ph, 3).viseme, r.visemes[3 + 3 * a + b])
            << "[" << kV1[a] << r.medial << kV2[b] << "] in " << word << ": " << cdv.choose(ph, 3).rule;
      }
    }
  }
}

// Table II: <i2> only in [tit] [ʃiʃ]; the other corpus vowels one viseme each.
TEST_P(CorpusContexts, TableIIVowelsOfTheLogatomes) {
  for (const Row& r : kTableI) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        const auto ph = logatome(r, kV1[a], kV2[b], GetParam());
        std::string v1 = kV1[a];
        if (v1 == "i") v1 = (r.initial == "t" || r.initial == "ʃ") ? "i2" : "i1";
        EXPECT_EQ(cdv.choose(ph, 2).viseme, v1) << r.initial << kV1[a] << r.medial << kV2[b];
        EXPECT_EQ(cdv.choose(ph, 4).viseme, kV2[b]) << r.initial << kV1[a] << r.medial << kV2[b];
        EXPECT_EQ(cdv.choose(ph, 0).viseme, "rest");
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(StressMarkedAndUnmarked, CorpusContexts, ::testing::Bool());

// "Only one representative of each homophene was used" (§IV): the others
// share its row.
TEST(CorpusContexts, HomophenesShareTheirRepresentativesRow) {
  const VisemeModel cdv = VisemeModel::builtin("cdv");
  const std::vector<std::pair<std::string, std::string>> members = {{"b", "p"}, {"m", "p"}, {"v", "f"},
                                                                    {"d", "t"}, {"n", "t"}, {"z", "s"},
                                                                    {"ʒ", "ʃ"}, {"ɲ", "ʎ"}, {"g", "k"}};
  for (const auto& [member, rep] : members) {
    for (const char* v1 : kV1) {
      for (const char* v2 : kV2) {
        const auto a = phones("sil " + member + " ˈ" + v1 + " " + member + " " + v2 + " sil");
        const auto b = phones("sil " + rep + " ˈ" + v1 + " " + rep + " " + v2 + " sil");
        EXPECT_EQ(cdv.choose(a, 1).viseme, cdv.choose(b, 1).viseme) << member << v1;
        EXPECT_EQ(cdv.choose(a, 3).viseme, cdv.choose(b, 3).viseme) << v1 << member << v2;
      }
    }
  }
}

// In the paper's stimuli the logatome follows "Eu falo" [ew ˈfalʊ]: its first
// consonant then comes after an unstressed [ʊ] and before the stressed V1,
// and must still get its word-initial viseme.
TEST(CorpusContexts, CarrierPhraseKeepsTheWordInitialContext) {
  const VisemeModel cdv = VisemeModel::builtin("cdv");
  for (const Row& r : kTableI) {
    for (int a = 0; a < 3; ++a) {
      const auto ph = phones("sil e w ˈf a l ʊ " + r.initial + " ˈ" + kV1[a] + " " + r.medial + " ɐ sil");
      const auto c = cdv.choose(ph, 7);
      EXPECT_EQ(c.viseme, r.visemes[a]) << "Eu falo " << r.initial << kV1[a] << ": " << c.rule;
    }
  }
}

// The 21 'V1V2 logatomes: V1 ∈ [i e ɛ a ɔ o u] by Table II's groups.
TEST(CorpusContexts, VowelVowelLogatomes) {
  const VisemeModel cdv = VisemeModel::builtin("cdv");
  const std::vector<std::pair<std::string, std::string>> v1 = {
      {"i", "i1"}, {"e", "ɐ"}, {"ɛ", "a"}, {"a", "a"}, {"ɔ", "ɐ"}, {"o", "u"}, {"u", "u"}};
  for (const auto& [v, expected] : v1)
    for (const char* v2 : kV2) {
      const auto ph = phones("sil ˈ" + v + " " + v2 + " sil");
      EXPECT_EQ(cdv.choose(ph, 1).viseme, expected) << v << v2;
      EXPECT_EQ(cdv.choose(ph, 2).viseme, v2) << v << v2;
    }
}

}  // namespace
}  // namespace fala::visemes
