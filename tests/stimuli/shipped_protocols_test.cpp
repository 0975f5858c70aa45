// The two protocols shipped in protocols/: the paper's experiment (§VI) and the demo.
#include <set>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/recordings.h"

#include "support/test_support.h"

namespace fala::stimuli {
namespace {

Protocol shipped(const std::string& name) {
  return loadProtocol(test::sourceDir() / "protocols" / name);
}

// §VI: C = [p t k f s ʃ l ʎ ʁ], V1V2 ∈ {iɪ, aɐ, uʊ}: 'CV1CV2 with one consonant.
void expectThePapersLogatomes(const Protocol& p) {
  ASSERT_EQ(p.items.size(), 27u);
  std::set<std::vector<std::string>> expected;
  for (std::string c : {"p", "t", "k", "f", "s", "ʃ", "l", "ʎ", "ʁ"})
    for (auto [v1, v2] : {std::pair{"i", "ɪ"}, {"a", "ɐ"}, {"u", "ʊ"}}) expected.insert({c, v1, c, v2});
  std::set<std::vector<std::string>> found;
  std::set<std::string> orthographies;
  for (const Item& item : p.items) {
    found.insert(item.transcription.phoneSequence());
    EXPECT_TRUE(item.transcription.words[0].phones[0].stressed) << item.id;  // tonic first syllable
    orthographies.insert(item.orthography);
  }
  EXPECT_EQ(found, expected);
  EXPECT_EQ(orthographies.size(), 27u);  // every response button distinct
  EXPECT_EQ(p.noise.snrs_db, (std::vector<double>{0, -6, -12, -18, -24}));
  EXPECT_EQ(p.carrier.text, "Eu falo");
  EXPECT_EQ(p.items.size() * p.noise.snrs_db.size() * p.conditions.size(), 405u);
}

TEST(ShippedProtocols, DemartinoViolaro) {
  const Protocol p = shipped("demartino-violaro.toml");
  expectThePapersLogatomes(p);
  EXPECT_EQ(p.speech.source, SpeechSource::Recordings);
  ASSERT_EQ(p.conditions.size(), 3u);
  EXPECT_EQ(p.conditions[0].kind, ConditionKind::AudioOnly);
  EXPECT_EQ(p.conditions[1].kind, ConditionKind::Video);
  EXPECT_EQ(p.conditions[2].kind, ConditionKind::TalkingHead);
}

TEST(ShippedProtocols, Demo) {
  const Protocol p = shipped("demo.toml");
  expectThePapersLogatomes(p);
  EXPECT_EQ(p.speech.source, SpeechSource::Tts);
  ASSERT_EQ(p.conditions.size(), 3u);
  EXPECT_EQ(p.conditions[0].kind, ConditionKind::AudioOnly);
  EXPECT_EQ(p.conditions[1].model, "cdv");
  EXPECT_EQ(p.conditions[2].model, "civ");
  EXPECT_NO_THROW(checkRecordings(p));
  std::set<std::string> names;
  for (const Item& item : p.items)
    for (double snr : p.noise.snrs_db)
      for (const Condition& c : p.conditions) names.insert(stimulusFileName(p, item, snr, c));
  EXPECT_EQ(names.size(), 405u);
  EXPECT_TRUE(names.count("papa_m24_th-civ.mkv"));
}

TEST(Recordings, MissingFilesAreAllListedWithWhatToRecord) {
  const auto dir = test::scratchDir("recordings");
  const std::string text = readFile(test::sourceDir() / "protocols" / "demartino-violaro.toml");
  test::writeText(dir / "paper.toml", text);
  // Two items fully present: they must not be listed.
  for (const char* id : {"papa", "pipi"})
    for (const char* ext : {".wav", ".TextGrid", ".mkv"})
      test::writeText(dir / "recordings/demartino-violaro" / (std::string(id) + ext), "x");
  const Protocol p = loadProtocol(dir / "paper.toml");
  try {
    checkRecordings(p);
    FAIL() << "expected the missing recordings to be listed";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.where().key, "speech.recordings");
    EXPECT_EQ(e.where().line, p.speech.recordings.line);
    EXPECT_NE(m.find("75 recording file(s) missing"), std::string::npos)
        << m;  // 25 items × (wav, TextGrid, mkv)
    EXPECT_NE(m.find("{item}.wav"), std::string::npos);
    EXPECT_NE(m.find("lhalha.TextGrid"), std::string::npos);
    EXPECT_NE(m.find("ruru.mkv"), std::string::npos);
    EXPECT_NE(m.find("\"Eu falo LHALHA\""), std::string::npos) << m;
    EXPECT_EQ(m.find("papa.wav"), std::string::npos);
    EXPECT_EQ(m.find("pipi.mkv"), std::string::npos);
  }
}

TEST(ShippedProtocols, DemoAdaptive) {
  const Protocol p = shipped("demo-adaptive.toml");
  EXPECT_EQ(p.items.size(), 27u);
  ASSERT_TRUE(p.procedure.adaptive());
  EXPECT_EQ(p.procedure.ruleName, "1-up-1-down");
  EXPECT_EQ(p.procedure.srtReversals, 8);
  EXPECT_EQ(p.noise.snrs_db.size(), 43u);  // the grid −36 … 6 dB
  ASSERT_EQ(p.conditions.size(), 2u);
  EXPECT_EQ(p.conditions[0].kind, ConditionKind::AudioOnly);
  EXPECT_EQ(p.conditions[1].kind, ConditionKind::TalkingHead);
  // Everything else as the constant demo: the same speaker, levels and noise.
  const Protocol demo = shipped("demo.toml");
  EXPECT_EQ(p.study.seed, demo.study.seed);
  EXPECT_EQ(p.speech.tts.rate_wpm, demo.speech.tts.rate_wpm);
  EXPECT_EQ(p.levels.speechRms_dbfs, demo.levels.speechRms_dbfs);
  EXPECT_EQ(p.noise.leadIn_s, demo.noise.leadIn_s);
}

TEST(ShippedProtocols, ReadmeExampleLoads) {
  const std::string readme = readFile(test::sourceDir() / "protocols" / "README.md");
  const size_t begin = readme.find("```toml\n");
  ASSERT_NE(begin, std::string::npos);
  const size_t end = readme.find("```", begin + 8);
  const Protocol p = parseProtocol(readme.substr(begin + 8, end - begin - 8), "README.md", ".");
  EXPECT_EQ(p.study.id, "mini");
  EXPECT_EQ(p.levels.policy, LevelPolicy::FixedNoise);  // the documented defaults
  EXPECT_EQ(p.noise.leadIn_s, 0.5);
  EXPECT_EQ(p.noise.ramp_s, 0.05);
  EXPECT_EQ(p.conditions[0].still, StillFrame::NeutralFace);
  EXPECT_EQ(p.speech.tts.rate_wpm, 175);
  EXPECT_EQ(p.output.naming, "{item}_{snr}_{condition}.mkv");
}

}  // namespace
}  // namespace fala::stimuli
