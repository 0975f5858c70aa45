// Loading viseme model files: the bundled models, and malformed files that
// must give an InputError naming the file, the line and the key.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/phonetics/inventory.h"
#include "fala/visemes/viseme.h"

#include "support/test_support.h"
#include "viseme_test_util.h"

namespace fala::visemes {
namespace {

// A small valid model: one consonant group with a full Table I row, one
// vowel group, rest.
const std::string kValid = R"(format = "fala-visemes"
format_version = 1
name = "tiny"
rest_lip_gap_mm = 0.0
[sources]
a = "test"
[rules]
never_stressed = ["ɐ"]
isolated_context = "a"
[groups.p]
kind = "consonantal"
phones = ["p"]
[groups.p.contexts]
"#_i" = { viseme = "p1", reading = "read" }
"#_a" = { viseme = "p1", reading = "read" }
"#_u" = { viseme = "p2", reading = "read" }
"i_ɪ" = { viseme = "p1", reading = "read" }
"i_ɐ" = { viseme = "p1", reading = "read" }
"i_ʊ" = { viseme = "p1", reading = "read" }
"a_ɪ" = { viseme = "p1", reading = "read" }
"a_ɐ" = { viseme = "p1", reading = "read" }
"a_ʊ" = { viseme = "p1", reading = "read" }
"u_ɪ" = { viseme = "p2", reading = "read" }
"u_ɐ" = { viseme = "p1", reading = "reconstructed", note = "why" }
"u_ʊ" = { viseme = "p2", reading = "read" }
[groups.a]
kind = "vocalic"
phones = ["a", "ɐ"]
context_class = "a"
viseme = "a"
[groups.rest]
kind = "rest"
phones = ["sil"]
viseme = "rest"
[[visemes]]
name = "rest"
kind = "rest"
target = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
instant = 0.5
provisional = true
[[visemes]]
name = "p1"
kind = "consonantal"
target = [0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -3, -1]
instant = -0.3
provisional = true
[[visemes]]
name = "p2"
kind = "consonantal"
target = [0, -1, 3, -4, -1, 2, 0, -1, 3, 0, -3, -1]
instant = -0.3
provisional = true
[[visemes]]
name = "a"
kind = "vocalic"
target = [0, 1, 0, 0, -4, 0, 0, -11, -2, 0, -10, -3]
instant = 0.5
provisional = true
)";

/// 1-based number of the first line of `text` that begins with `prefix`.
int lineOf(const std::string& text, const std::string& prefix) {
  if (text.compare(0, prefix.size(), prefix) == 0) return 1;
  const size_t at = text.find("\n" + prefix);
  EXPECT_NE(at, std::string::npos) << prefix;
  return 2 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

struct Broken {
  const char* what;
  std::string from, to;  ///< the edit made to kValid
  std::string lineText;  ///< the text on the line the error must name (after the edit)
  std::string key;       ///< the key the error must name
};

std::vector<Broken> brokenCases() {
  return {
      {"target of 11 numbers", "target = [0, -1, 3, -4, -1, 2, 0, -1, 3, 0, -3, -1]",
       "target = [0, -1, 3, -4, -1, 2, 0, -1, 3, 0, -3]", "target = [0, -1, 3, -4, -1, 2, 0, -1, 3, 0, -3]",
       "visemes[2].target"},
      {"target not numbers", "target = [0, 1, 0, 0, -4", "target = [0, \"x\", 0, 0, -4", "target = [0, \"x\"",
       "visemes[3].target[1]"},
      {"instant outside [-1, 1]", "instant = -0.3\nprovisional = true\n[[visemes]]\nname = \"p2\"",
       "instant = -1.5\nprovisional = true\n[[visemes]]\nname = \"p2\"", "instant = -1.5",
       "visemes[1].instant"},
      {"unknown viseme referenced", "\"#_u\" = { viseme = \"p2\"", "\"#_u\" = { viseme = \"p9\"",
       "\"#_u\" = { viseme = \"p9\"", "groups.p.contexts.#_u.viseme"},
      {"context missing", "\"a_ʊ\" = { viseme = \"p1\", reading = \"read\" }\n", "", "[groups.p.contexts]",
       "groups.p.contexts.a_ʊ"},
      {"context covered twice (TOML duplicate key)", "\"u_ʊ\" = { viseme = \"p2\", reading = \"read\" }\n",
       "\"u_ʊ\" = { viseme = \"p2\", reading = \"read\" }\n\"u_ʊ\" = { viseme = \"p1\", reading = \"read\" "
       "}\n",
       "\"u_ʊ\" = { viseme = \"p1\"", ""},
      {"unknown context", "\"u_ʊ\" = { viseme", "\"u_o\" = { viseme", "\"u_o\"", "groups.p.contexts.u_o"},
      {"reconstructed context without a reason", "reading = \"reconstructed\", note = \"why\" }",
       "reading = \"reconstructed\" }", "\"u_ɐ\"", "groups.p.contexts.u_ɐ.note"},
      {"missing field", "instant = 0.5\nprovisional = true\n[[visemes]]\nname = \"p1\"",
       "instant = 0.5\n[[visemes]]\nname = \"p1\"", "[[visemes]]", "visemes[0].provisional"},
      {"misspelt field", "instant = -0.3\nprovisional = true\n[[visemes]]\nname = \"p2\"",
       "instnat = -0.3\nprovisional = true\n[[visemes]]\nname = \"p2\"", "instnat", "visemes[1].instnat"},
      {"phone in two groups", "phones = [\"a\", \"ɐ\"]", "phones = [\"a\", \"p\"]", "phones = [\"a\", \"p\"]",
       "groups.a.phones"},
      {"vowel group without context class", "context_class = \"a\"\n", "", "[groups.a]",
       "groups.a.context_class"},
      {"bad context class", "context_class = \"a\"", "context_class = \"o\"", "context_class = \"o\"",
       "groups.a.context_class"},
      {"consonantal viseme for a vowel group", "context_class = \"a\"\nviseme = \"a\"",
       "context_class = \"a\"\nviseme = \"p1\"", "viseme = \"p1\"", "groups.a.viseme"},
      {"unused viseme", "name = \"a\"\nkind",
       "name = \"z9\"\nkind = \"vocalic\"\ntarget = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\ninstant = 0.5\n"
       "provisional = true\n[[visemes]]\nname = \"a\"\nkind",
       "name = \"z9\"", "visemes[3].name"},
      {"invalid TOML", "kind = \"rest\"\nphones", "kind = \"rest\nphones", "kind = \"rest", ""},
      {"wrong format", "format = \"fala-visemes\"", "format = \"other\"", "format = \"other\"", "format"},
      {"per-point instants of 3 values", "instant = -0.3\nprovisional = true\n[[visemes]]\nname = \"p2\"",
       "instant = -0.3\ninstants = [0.1, 0.2, 0.3]\nprovisional = true\n[[visemes]]\nname = \"p2\"",
       "instants = [0.1, 0.2, 0.3]", "visemes[1].instants"},
      {"per-point instant outside [-1, 1]", "instant = -0.3\nprovisional = true\n[[visemes]]\nname = \"p2\"",
       "instant = -0.3\ninstants = [0.1, 0.2, 1.3, 0.4]\nprovisional = true\n[[visemes]]\nname = \"p2\"",
       "instants = [0.1, 0.2, 1.3, 0.4]", "visemes[1].instants[2]"},
      {"unknown contact", "instant = -0.3\nprovisional = true\n[[visemes]]\nname = \"p2\"",
       "instant = -0.3\ncontact = \"lips\"\nprovisional = true\n[[visemes]]\nname = \"p2\"",
       "contact = \"lips\"", "visemes[1].contact"},
  };
}

TEST(ModelFile, TinyValidModelLoads) {
  const auto dir = fala::test::scratchDir("visemes-valid");
  fala::test::writeText(dir / "tiny.toml", kValid);
  const VisemeModel m = VisemeModel::load(dir / "tiny.toml");
  EXPECT_EQ(m.name(), "tiny");
  EXPECT_EQ(m.visemes().size(), 4u);
  EXPECT_EQ(m.choose(test::phones("sil p ˈa sil"), 1).viseme, "p1");
}

TEST(ModelFile, TextInMemoryParsesLikeTheFileAndNamesTheGivenPath) {
  const VisemeModel m = VisemeModel::parse(kValid, "memory.toml");
  EXPECT_EQ(m.name(), "tiny");
  EXPECT_EQ(m.visemes().size(), 4u);
  EXPECT_EQ(m.choose(test::phones("sil p ˈa sil"), 1).viseme, "p1");
  try {
    VisemeModel::parse(replaced(kValid, "name = \"tiny\"", "name = 3"), "memory.toml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "memory.toml");
    EXPECT_EQ(e.where().line, 3) << e.what();
  }
}

// Regression (fuzz/protocol_fuzzer, same TOML reader): a table header with no
// key after "[[" made toml++ 3.3.0 abort on an assertion.
TEST(ModelFile, TomlArrayHeaderWithoutKeyIsAnInputError) {
  const std::string text = replaced(kValid, "[rules]", "[[ (no key)\n[rules]");
  try {
    VisemeModel::parse(text, "memory.toml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, lineOf(text, "[[ (no key)")) << e.what();
    EXPECT_NE(std::string(e.what()).find("table header needs a key"), std::string::npos) << e.what();
  }
}

TEST(ModelFile, MalformedFilesNameFileLineAndKey) {
  const auto dir = fala::test::scratchDir("visemes-broken");
  int n = 0;
  for (const Broken& b : brokenCases()) {
    const std::string text = replaced(kValid, b.from, b.to);
    const auto path = dir / ("broken" + std::to_string(n++) + ".toml");
    fala::test::writeText(path, text);
    try {
      VisemeModel::load(path);
      ADD_FAILURE() << b.what << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, path.string()) << b.what;
      EXPECT_EQ(e.where().line, lineOf(text, b.lineText)) << b.what << ": " << e.what();
      if (!b.key.empty()) {
        EXPECT_EQ(e.where().key, b.key) << b.what << ": " << e.what();
      }
    }
  }
}

TEST(ModelFile, PerPointInstantsAndContactsAreRead) {
  const auto dir = fala::test::scratchDir("visemes-instants");
  const std::string text = replaced(
      kValid, "instant = -0.3\nprovisional = true\n[[visemes]]\nname = \"p2\"",
      "instant = -0.3\ninstants = [-0.2, 0.1, -0.3, 0.4]\ncontact = \"bilabial\"\nprovisional = true\n"
      "[[visemes]]\nname = \"p2\"");
  fala::test::writeText(dir / "tiny.toml", text);
  const VisemeModel m = VisemeModel::load(dir / "tiny.toml");
  const Viseme& p1 = m.viseme("p1");
  EXPECT_EQ(p1.instants, (std::array<double, 4>{-0.2, 0.1, -0.3, 0.4}));
  EXPECT_EQ(p1.contact, Viseme::Contact::Bilabial);
  // Without `instants` every point takes `instant`; without `contact` there is none.
  EXPECT_EQ(m.viseme("p2").instants, (std::array<double, 4>{-0.3, -0.3, -0.3, -0.3}));
  EXPECT_EQ(m.viseme("p2").contact, Viseme::Contact::None);
  // The track carries each point's target time.
  phonetics::Transcription t;
  t.phones = test::phones("sil p ˈa sil");
  for (size_t i = 0; i < t.phones.size(); ++i)
    t.phones[i].start_s = 0.1 * i, t.phones[i].end_s = 0.1 * (i + 1);
  const VisemeTrack track = assignVisemes(t, m);
  EXPECT_NEAR(track[1].pointTarget_s[0], 0.1 - 0.02, 1e-12);
  EXPECT_NEAR(track[1].pointTarget_s[3], 0.1 + 0.04, 1e-12);
  EXPECT_EQ(track[1].contact, Viseme::Contact::Bilabial);
}

TEST(ModelFile, BundledModelsMarkTheContacts) {
  for (const char* name : {"cdv", "civ"}) {
    const VisemeModel m = VisemeModel::builtin(name);
    for (const Viseme& v : m.visemes()) {
      const bool bilabial = v.phones == std::vector<std::string>{"p", "b", "m"};
      const bool labiodental = v.phones == std::vector<std::string>{"f", "v"};
      EXPECT_EQ(v.contact == Viseme::Contact::Bilabial, bilabial) << name << " " << v.name;
      EXPECT_EQ(v.contact == Viseme::Contact::Labiodental, labiodental) << name << " " << v.name;
    }
  }
}

TEST(ModelFile, MissingFileAndUnknownBuiltinAreInputErrors) {
  EXPECT_THROW(VisemeModel::load(fala::test::scratchDir("visemes-none") / "absent.toml"), InputError);
  EXPECT_THROW(VisemeModel::builtin("../cdv"), InputError);
  EXPECT_THROW(VisemeModel::builtin("nosuchmodel"), InputError);
}

TEST(ModelFile, BundledModelsHaveThePapersVisemeNames) {
  const VisemeModel cdv = VisemeModel::builtin("cdv");
  std::vector<std::string> names;
  for (const Viseme& v : cdv.visemes()) names.push_back(v.name);
  std::sort(names.begin(), names.end());
  std::vector<std::string> expected = {"p1", "p2", "f1", "f2", "t1", "t2", "s1", "s2", "l1", "l2",
                                       "l3", "l4", "ʃ1", "ʃ2", "ʎ1", "ʎ2", "ʎ3", "k1", "k2", "k3",
                                       "r1", "r2", "i1", "i2", "a",  "u",  "ɪ",  "ɐ",  "ʊ",  "rest"};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names, expected);
  int consonantal = 0, vocalic = 0;
  for (const Viseme& v : cdv.visemes()) {
    consonantal += v.kind == "consonantal";
    vocalic += v.kind == "vocalic";
    EXPECT_TRUE(v.provisional) << v.name << ": no measured values yet";
    EXPECT_FALSE(v.note.empty()) << v.name << ": provenance missing";
    EXPECT_FALSE(v.phones.empty()) << v.name;
  }
  EXPECT_EQ(consonantal, 22);
  EXPECT_EQ(vocalic, 7);
  EXPECT_EQ(cdv.name(), "cdv");
  EXPECT_EQ(VisemeModel::builtin("civ").name(), "civ");
}

// Every phone of fala's inventory (the phonetics module's, so a phone added
// there without a viseme fails here) maps to a viseme in both models.
TEST(ModelFile, EveryInventoryPhoneMapsInBothModels) {
  std::vector<std::string> inventory;
  for (const auto& info : phonetics::Inventory::brazilianPortuguese().phones()) inventory.push_back(info.ipa);
  for (const char* name : {"cdv", "civ"}) {
    const VisemeModel m = VisemeModel::builtin(name);
    for (const std::string& p : inventory) {
      for (const std::string& seq : {"sil " + p + " sil", "sil ˈa " + p + " ɐ sil", p}) {
        const auto ph = test::phones(seq);
        const size_t i = ph.size() == 3 ? 1 : (ph.size() == 1 ? 0 : 2);
        VisemeModel::Choice c;
        ASSERT_NO_THROW(c = m.choose(ph, i)) << name << " [" << p << "] in " << seq;
        EXPECT_NO_THROW(m.viseme(c.viseme)) << name << " " << c.viseme;
      }
    }
    EXPECT_EQ(m.phones().size(), inventory.size()) << name << ": phones beyond the inventory";
  }
}

}  // namespace
}  // namespace fala::visemes
