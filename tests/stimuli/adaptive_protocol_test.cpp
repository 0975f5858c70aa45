// Adaptive protocols ([procedure], docs/adaptive.md): the fixture's values,
// each validation error at its key, the clean clips of an adaptive build,
// and the run-time mix against the master a constant-stimuli build writes.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/media/audio.h"
#include "fala/media/clip_reader.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/runtime_mix.h"

#include "support/test_support.h"

namespace fala::stimuli {
namespace {
namespace fs = std::filesystem;

std::string fixtureText() {
  return readFile(test::fixture("protocols/adaptive-mini.toml"));
}

// The fixture with its [procedure] table replaced by `procedure`.
std::string withProcedure(const std::string& procedure) {
  std::string s = fixtureText();
  const size_t at = s.find("[procedure]"), end = s.find("[[conditions]]");
  return s.substr(0, at) + procedure + "\n" + s.substr(end);
}

std::string errorOf(const std::string& text, SourceLocation* where = nullptr) {
  try {
    parseProtocol(text, "adaptive.toml", ".");
  } catch (const InputError& e) {
    if (where) *where = e.where();
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for\n" << text;
  return "";
}

TEST(AdaptiveProtocol, TheFixtureReadsAsWritten) {
  const Protocol p = loadProtocol(test::fixture("protocols/adaptive-mini.toml"));
  const ProcedureSettings& a = p.procedure;
  EXPECT_TRUE(a.adaptive());
  EXPECT_EQ(a.down, 1);
  EXPECT_DOUBLE_EQ(a.targetPercent, 50);
  EXPECT_DOUBLE_EQ(a.start_db, 0);
  EXPECT_EQ(a.steps_db, (std::vector<double>{4, 2}));
  EXPECT_EQ(a.stepReversals, (std::vector<int>{2}));
  EXPECT_DOUBLE_EQ(a.downStep_db(1), 4);
  EXPECT_DOUBLE_EQ(a.downStep_db(2), 2);
  EXPECT_EQ(a.stopReversals, 8);
  EXPECT_EQ(a.maxTrials, 60);
  EXPECT_EQ(a.srtReversals, 6);
  // The grid stands for snrs_db: −30 … 6 dB by 1 dB.
  ASSERT_EQ(p.noise.snrs_db.size(), 37u);
  EXPECT_DOUBLE_EQ(p.noise.snrs_db.front(), -30);
  EXPECT_DOUBLE_EQ(p.noise.snrs_db[30], 0);
  EXPECT_EQ(cleanStimulusFileName(p, p.items[0], p.conditions[1]), "papa_clean_head.mkv");
  // A protocol without [procedure] is constant stimuli, as before.
  EXPECT_FALSE(loadProtocol(test::fixture("protocols/minimal.toml")).procedure.adaptive());
}

TEST(AdaptiveProtocol, TheRulesTargetTheirPoints) {
  const std::string common =
      "kind = \"adaptive\"\nstart_snr_db = 0\nmin_snr_db = -20\nmax_snr_db = 10\nsteps_db = [2]\n";
  const Protocol two =
      parseProtocol(withProcedure("[procedure]\nrule = \"1-up-2-down\"\n" + common), "a", ".");
  EXPECT_NEAR(two.procedure.targetPercent, 70.71, 0.01);  // Levitt (1971): p² = 0.5
  const Protocol three =
      parseProtocol(withProcedure("[procedure]\nrule = \"1-up-3-down\"\n" + common), "a", ".");
  EXPECT_NEAR(three.procedure.targetPercent, 79.37, 0.01);  // p³ = 0.5
  const Protocol w = parseProtocol(
      withProcedure("[procedure]\nrule = \"weighted\"\ntarget_percent = 75\n" + common), "a", ".");
  EXPECT_DOUBLE_EQ(w.procedure.upStep_db(0), 6);  // Kaernbach (1991): 2 · 0.75 / 0.25
}

TEST(AdaptiveProtocol, EachBadValueIsAnErrorAtItsKey) {
  const std::string base =
      "[procedure]\nkind = \"adaptive\"\nstart_snr_db = 0\nmin_snr_db = -20\nmax_snr_db = 10\n";
  struct Case {
    std::string procedure, key, words;
  };
  const Case cases[] = {
      {base + "steps_db = [2.5]", "procedure.steps_db", "not a multiple of grid_db"},
      {base + "steps_db = [4, 2]", "procedure.step_reversals", "one reversal count per change of step"},
      {base + "steps_db = [4, 2]\nstep_reversals = [2.5]", "procedure.step_reversals",
       "whole reversal counts"},
      {base + "steps_db = [2]\nrule = \"weighted\"\ntarget_percent = 70", "procedure.steps_db",
       "Kaernbach 1991"},
      {base + "steps_db = [2]\nstop_reversals = 0", "procedure.stop_reversals", "a track must end"},
      {base + "steps_db = [2]\nstop_reversals = 4\nsrt_reversals = 6", "procedure.srt_reversals",
       "at most stop_reversals"},
      {base + "steps_db = [2]\nrule = \"2-down\"", "procedure.rule", "1-up-1-down"},
      {"[procedure]\nkind = \"adaptive\"\nstart_snr_db = 0.5\nmin_snr_db = -20\nmax_snr_db = 10\nsteps_db = "
       "[2]",
       "procedure.start_snr_db", "on the grid"},
      {"[procedure]\nkind = \"adaptive\"\nstart_snr_db = 0\nmin_snr_db = 10\nmax_snr_db = -20\nsteps_db = "
       "[2]",
       "procedure.max_snr_db", "above min_snr_db"},
      {"[procedure]\nkind = \"constant\"\nsteps_db = [2]", "procedure.steps_db", "unknown key"},
  };
  for (const Case& c : cases) {
    SourceLocation where;
    const std::string e = errorOf(withProcedure(c.procedure), &where);
    EXPECT_EQ(where.key, c.key) << e;
    EXPECT_NE(e.find(c.words), std::string::npos) << e;
    EXPECT_NE(e.find("adaptive.toml:"), std::string::npos) << e;
  }
  // [session.schedule] means nothing to interleaved tracks: refused rather than ignored.
  {
    SourceLocation at;
    const std::string e = errorOf(fixtureText() + "\n[session.schedule]\nmax_run_snr = 3\n", &at);
    EXPECT_EQ(at.key, "session.schedule") << e;
    EXPECT_NE(e.find("does not apply"), std::string::npos) << e;
  }
  // snrs_db means nothing to an adaptive protocol: refused rather than ignored.
  std::string withSnrs = fixtureText();
  withSnrs.replace(withSnrs.find("[noise]\n"), 8, "[noise]\nsnrs_db = [0, -6]\n");
  SourceLocation where;
  const std::string e = errorOf(withSnrs, &where);
  EXPECT_EQ(where.key, "noise.snrs_db") << e;
  EXPECT_NE(e.find("takes its SNRs from [procedure]"), std::string::npos) << e;
}

// ---- the build and the run-time mix ----

// An audio-only study on a short grid, adaptive or as the constant-stimuli
// protocol whose snrs_db is that grid (same seed, items, levels).
std::string smallStudy(bool adaptive) {
  std::string s =
      "[study]\nid = \"twin\"\ntitle = \"t\"\nseed = 20240605\n\n"
      "[carrier]\ntext = \"Eu falo\"\ntranscription = \"ew ˈfalʊ\"\n\n"
      "[[items]]\nid = \"papa\"\northography = \"PAPA\"\ntranscription = \"ˈpapɐ\"\n\n"
      "[[items]]\nid = \"xaxa\"\northography = \"XAXA\"\ntranscription = \"ˈʃaʃɐ\"\n\n"
      "[speech]\nsource = \"tts\"\n\n"
      "[levels]\npolicy = \"fixed-speech\"\nspeech_rms_dbfs = -20\npeak_limit_dbfs = -6\n\n"
      "[[conditions]]\nid = \"audio\"\nkind = \"audio-only\"\n\n";
  if (adaptive)
    return s +
           "[noise]\nlead_in_s = 0.2\nlead_out_s = 0.2\n\n"
           "[procedure]\nkind = \"adaptive\"\nstart_snr_db = 0\nmin_snr_db = -12\nmax_snr_db = 0\n"
           "grid_db = 4\nsteps_db = [4]\nstop_reversals = 4\nsrt_reversals = 2\n";
  return s + "[noise]\nsnrs_db = [-12, -8, -4, 0]\nlead_in_s = 0.2\nlead_out_s = 0.2\n";
}

fs::path build(const std::string& name, const std::string& protocol) {
  const fs::path dir = test::scratchDir("adaptive-build-" + name);
  fs::remove_all(dir);
  test::writeText(dir / "in" / "protocol.toml", protocol);
  // Each build in its own process: espeak-ng keeps state between syntheses
  // of one process, so two builds in one process may speak differently.
  const test::RunResult r = test::runFala(
      {"stimuli", "build", (dir / "in" / "protocol.toml").string(), "-o", (dir / "set").string()});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return dir / "set";
}

TEST(AdaptiveBuild, ARunTimeMixIsSampleForSampleTheMasterOfTheConstantBuildAtThatSnr) {
  const fs::path adaptive = build("adaptive", smallStudy(true)),
                 constant = build("constant", smallStudy(false));
  const nlohmann::json ma = nlohmann::json::parse(readFile(adaptive / "manifest.json"));
  const nlohmann::json mc = nlohmann::json::parse(readFile(constant / "manifest.json"));
  // The peak limit binds (−6 dBFS with loud speech at −12 dB SNR): the same G from the same grid.
  EXPECT_LT(mc.at("global_gain").get<double>(), 1.0);
  EXPECT_EQ(ma.at("global_gain").get<double>(), mc.at("global_gain").get<double>());
  EXPECT_EQ(ma.at("procedure"), "adaptive");
  ASSERT_EQ(ma.at("files").size(), 2u);  // one clean clip per item × condition
  EXPECT_FALSE(fs::exists(adaptive / "papa_0_audio.mkv"));

  const Protocol p = loadProtocol(adaptive / "protocol.toml");
  const RuntimeMixer mixer(p, adaptive, ma.at("global_gain").get<double>());
  int compared = 0;
  for (size_t i = 0; i < p.items.size(); ++i)
    for (double snr : {-12.0, -8.0, -4.0, 0.0}) {
      const media::AudioBuffer master =
          media::readAudio(constant / "masters" / (p.items[i].id + "_" + snrLabel(snr) + ".wav"));
      MixRecord record;
      const media::AudioBuffer mixed = mixer.mix(i, snr, &record);
      ASSERT_EQ(mixed.frames(), master.frames()) << p.items[i].id << " " << snr;
      EXPECT_EQ(mixed.toDouble(), master.toDouble()) << p.items[i].id << " at " << snr << " dB";
      EXPECT_NEAR(record.measuredSnr_db, snr, 1e-9);
      ++compared;
      // The clean clip covers exactly the mix: its audio has the mix's length.
      if (snr == 0) {
        media::ClipReader clip(adaptive / cleanStimulusFileName(p, p.items[i], p.conditions[0]));
        EXPECT_EQ(clip.readAudio().frames(), mixed.frames());
      }
    }
  EXPECT_EQ(compared, 8);
  SourceLocation where;
  try {
    mixer.mix(0, -3);
    ADD_FAILURE() << "an SNR off the grid was mixed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not on the protocol's SNR grid"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fala::stimuli
