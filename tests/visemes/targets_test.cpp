// Articulatory targets and instants: the properties the provisional values
// must have (docs/visemes.md, "Targets"), the civ baseline's consistency
// with cdv, and the timing of assignVisemes.
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/visemes/viseme.h"

#include "viseme_test_util.h"

namespace fala::visemes {
namespace {

using test::phones;

double at(const Viseme& v, Fiducial f, int axis) {
  return v.target.p[f][axis];
}
constexpr int X = 0, Y = 1, Z = 2;

class Targets : public ::testing::Test {
 protected:
  VisemeModel cdv = VisemeModel::builtin("cdv");
  VisemeModel civ = VisemeModel::builtin("civ");
  const Viseme& v(const char* name) const { return cdv.viseme(name); }
};

TEST_F(Targets, FlatRoundTrip) {
  std::array<double, 12> a{};
  for (int i = 0; i < 12; ++i) a[i] = i * 1.5 - 3;
  EXPECT_EQ(Posture::fromFlat(a).flat(), a);
  EXPECT_DOUBLE_EQ(Posture::fromFlat(a).p[P3].y, a[7]);
}

// [p b m]: P1 meets P3 (aperture 0 with the closed-mouth rest); no other
// viseme closes the lips (tolerance 1e-9 mm; others at least 0.4 mm open).
TEST_F(Targets, OnlyBilabialsCloseTheLips) {
  for (const VisemeModel* m : {&cdv, &civ}) {
    EXPECT_DOUBLE_EQ(m->restLipGap_mm(), 0.0);
    for (const Viseme& x : m->visemes()) {
      const bool bilabial = x.name[0] == 'p';
      const double aperture = m->lipAperture_mm(x.target);
      if (bilabial) {
        EXPECT_NEAR(aperture, 0.0, 1e-9) << m->name() << " " << x.name;
        EXPECT_LT(at(x, P4, Y), -1.0) << x.name << ": the jaw is slightly open during closure";
      } else if (x.name != "rest") {
        EXPECT_GE(aperture, 0.4) << m->name() << " " << x.name;
      }
    }
  }
}

// §IV: the [p] closure is reached one video frame (1/29.97 s) before the
// acoustic onset; for a 90–130 ms [p] that is an instant of −0.37 … −0.26.
TEST_F(Targets, BilabialInstantIsOneFrameEarly) {
  for (const char* name : {"p1", "p2"}) {
    EXPECT_LE(v(name).instant, -(1 / 29.97) / 0.130) << name;
    EXPECT_GE(v(name).instant, -(1 / 29.97) / 0.090) << name;
  }
  for (const Viseme& x : cdv.visemes()) {
    EXPECT_GE(x.instant, -1.0);
    EXPECT_LE(x.instant, 1.0);
    if (x.name[0] != 'p') {
      EXPECT_GE(x.instant, 0.0) << x.name << ": only plosive closures lead the segment";
    }
  }
}

TEST_F(Targets, VowelTargetsMatchPublishedRanges) {
  // Jaw (chin y): [a] 8–12 mm open, [i] [u] 2–4 mm (Vatikiotis-Bateson & Ostry 1995).
  EXPECT_LE(at(v("a"), P4, Y), -8.0);
  EXPECT_GE(at(v("a"), P4, Y), -12.0);
  for (const char* name : {"i1", "u"}) {
    EXPECT_LE(at(v(name), P4, Y), -2.0) << name;
    EXPECT_GE(at(v(name), P4, Y), -4.0) << name;
  }
  // [u]: protrusion 3–6 mm, mouth narrower; [i]: corners spread 3–5 mm.
  EXPECT_GE(at(v("u"), P1, Z), 3.0);
  EXPECT_LE(at(v("u"), P1, Z), 6.0);
  EXPECT_LE(at(v("u"), P2, X), -3.0);
  EXPECT_GE(at(v("i1"), P2, X), 3.0);
  EXPECT_LE(at(v("i1"), P2, X), 5.0);
  // Midline points do not move sideways (symmetric articulation).
  for (const Viseme& x : cdv.visemes())
    for (Fiducial f : {P1, P3, P4}) EXPECT_EQ(at(x, f, X), 0.0) << x.name;
}

TEST_F(Targets, ConsonantTargetsHaveTheirArticulation) {
  // [f v]: lower lip up (relative to the jaw) and back under the upper teeth.
  for (const char* name : {"f1", "f2"}) {
    EXPECT_LT(at(v(name), P3, Z), -1.0) << name;
    EXPECT_GT(at(v(name), P3, Y), at(v(name), P4, Y) * 0.8 + 2.0) << name;
  }
  // [ʃ]: both lips protruded even in unrounded contexts.
  EXPECT_GE(at(v("ʃ1"), P1, Z), 2.0);
  EXPECT_GE(at(v("ʃ1"), P3, Z), 2.0);
  // [s]: spread, teeth nearly closed: the highest jaw of all visemes.
  EXPECT_GT(at(v("s1"), P2, X), 2.0);
  for (const Viseme& x : cdv.visemes())
    if (x.name != "rest" && x.name[0] != 's') {
      EXPECT_LT(at(x, P4, Y), at(v("s1"), P4, Y) + 1e-9) << x.name;
    }
}

// Context-dependent variants differ as their contexts predict (mm).
TEST_F(Targets, ContextVariantsDiffer) {
  const std::vector<std::pair<const char*, const char*>> rounded = {
      {"p2", "p1"}, {"f2", "f1"}, {"s2", "s1"}, {"l3", "l1"}, {"l4", "l1"},
      {"ʃ2", "ʃ1"}, {"ʎ2", "ʎ1"}, {"ʎ3", "ʎ1"}, {"k3", "k1"}, {"r2", "r1"}};
  for (const auto& [r, u] : rounded) {
    EXPECT_GE(at(v(r), P1, Z) - at(v(u), P1, Z), 1.0) << r << " protrudes more than " << u;
    EXPECT_LE(at(v(r), P2, X) - at(v(u), P2, X), -1.5) << r << " is narrower than " << u;
  }
  for (const auto& [open, closed] :
       std::vector<std::pair<const char*, const char*>>{{"t2", "t1"}, {"l2", "l1"}, {"k2", "k1"}})
    EXPECT_LE(at(v(open), P4, Y) - at(v(closed), P4, Y), -2.0)
        << open << " opens the jaw more than " << closed;
  EXPECT_GT(at(v("i2"), P4, Y), at(v("i1"), P4, Y)) << "i2 between high-jaw consonants";
}

// civ: one viseme per homophene group, the context-weighted mean of cdv's.
TEST_F(Targets, CivIsTheWeightedMeanOfCdv) {
  EXPECT_EQ(civ.visemes().size(), 16u);
  for (const Viseme& x : civ.visemes()) {
    ASSERT_FALSE(x.derivedFrom.empty()) << x.name;
    std::array<double, 12> mean{};
    double total = 0, instant = 0;
    for (const auto& [name, w] : x.derivedFrom) {
      const auto t = cdv.viseme(name).target.flat();
      for (int k = 0; k < 12; ++k) mean[k] += w * t[k];
      instant += w * cdv.viseme(name).instant;
      total += w;
    }
    const auto t = x.target.flat();
    for (int k = 0; k < 12; ++k) EXPECT_NEAR(t[k], mean[k] / total, 0.006) << x.name << " component " << k;
    EXPECT_NEAR(x.instant, instant / total, 0.006) << x.name;
  }
  // Consonant weights are the number of Table I contexts of each cdv viseme.
  std::map<std::string, int> contexts;
  for (const char* c : {"p", "f", "t", "s", "l", "ʃ", "ʎ", "k", "ʁ"})
    for (const char* v1 : {"i", "a", "u"})
      for (const char* v2 : {"ɪ", "ɐ", "ʊ"}) {
        const std::string med = std::string(c) == "ʁ" ? "ɾ" : c;
        const auto ph = phones("sil " + std::string(c) + " ˈ" + v1 + " " + med + " " + v2 + " sil");
        contexts[cdv.choose(ph, 3).viseme]++;
        if (std::string(v2) == "ɪ") contexts[cdv.choose(ph, 1).viseme]++;
      }
  for (const Viseme& x : civ.visemes())
    if (x.kind == "consonantal") {
      for (const auto& [name, w] : x.derivedFrom) EXPECT_EQ(w, contexts[name]) << x.name << " ← " << name;
    }
}

TEST_F(Targets, CivMapsEachGroupToOneViseme) {
  for (const std::string& phone : civ.phones()) {
    std::set<std::string> chosen;
    for (const char* seq : {"sil # ˈi # ɪ sil", "sil # ˈu # ʊ sil", "sil ˈa # ɐ sil", "sil ˈt # t sil"}) {
      std::string s = seq;
      for (size_t at = s.find('#'); at != std::string::npos; at = s.find('#')) s.replace(at, 1, phone);
      const auto ph = phones(s);
      for (size_t i = 0; i < ph.size(); ++i)
        if (ph[i].ipa == phone) chosen.insert(civ.choose(ph, i).viseme);
    }
    EXPECT_EQ(chosen.size(), 1u) << "[" << phone << "]";
  }
  // Members of one homophene group share the civ viseme; groups of cdv and civ agree.
  EXPECT_EQ(civ.groupOf("b"), civ.groupOf("m"));
  for (const std::string& phone : cdv.phones()) EXPECT_EQ(civ.groupOf(phone), cdv.groupOf(phone)) << phone;
}

// Where context matters the two models differ: [p] before [u].
TEST_F(Targets, CdvAndCivDifferWhereContextMatters) {
  const auto ph = phones("sil p ˈu p ʊ sil");
  EXPECT_EQ(cdv.choose(ph, 1).viseme, "p2");
  EXPECT_EQ(civ.choose(ph, 1).viseme, "p");
  EXPECT_GE(cdv.viseme("p2").target.p[P1].z - civ.viseme("p").target.p[P1].z, 1.5);
  const auto pa = phones("sil p ˈa p ɐ sil");
  EXPECT_EQ(civ.choose(pa, 1).viseme, "p");
  EXPECT_NE(cdv.choose(ph, 1).viseme, cdv.choose(pa, 1).viseme);
}

TEST_F(Targets, AssignVisemesTimesEachTarget) {
  phonetics::Transcription t;
  t.sourceFile = "papa.TextGrid";
  t.phones = phones("sil p ˈa p ɐ sil");
  t.phones[1].end_s = 0.22;  // a longer [p]: 0.12 s
  t.phones[2].start_s = 0.22;
  const VisemeTrack track = assignVisemes(t, cdv);
  ASSERT_EQ(track.size(), t.phones.size());
  for (size_t i = 0; i < track.size(); ++i) {
    const Viseme& x = cdv.viseme(track[i].viseme);
    EXPECT_EQ(track[i].phoneIndex, i);
    EXPECT_EQ(track[i].phone, t.phones[i].ipa);
    EXPECT_DOUBLE_EQ(track[i].target_s, t.phones[i].start_s + x.instant * t.phones[i].duration_s());
    EXPECT_EQ(track[i].target.flat(), x.target.flat());
    EXPECT_FALSE(track[i].rule.empty());
  }
  EXPECT_LT(track[1].target_s, track[1].start_s) << "p closure before the acoustic onset";
  EXPECT_NEAR(track[1].start_s - track[1].target_s, 1 / 29.97, 0.01) << "about one video frame early";
}

TEST_F(Targets, AssignVisemesNamesTheFileOfAnUnknownPhone) {
  phonetics::Transcription t;
  t.sourceFile = "bad.lab";
  t.phones = phones("sil ˈa q sil");
  try {
    assignVisemes(t, cdv);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.lab");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().key, "q");
  }
}

}  // namespace
}  // namespace fala::visemes
