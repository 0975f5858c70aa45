// End-to-end: a model that `fala derive` wrote from synthetic tracks, taken by
// --model <path> everywhere a model name is accepted (`visemes`, `trajectory`,
// `render`) and by a protocol's talking-head condition (`model = "<file>"`);
// a malformed or missing model file is an input error naming it (exit 2).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fala/core/files.h"
#include "fala/media/audio.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/visemes/viseme.h"

#include "../derive/synthetic_tracks.h"
#include "support/test_support.h"

namespace fala {
namespace {
namespace fs = std::filesystem;

// [pata] with every phone measured by the synthetic corpus: [p] in #_a, [a],
// [t] in a_ɐ, [ɐ] (docs/derive.md "Proof").
constexpr const char* kPata = "0 0.3 sil\n0.3 0.41 p\n0.41 0.59 a\n0.59 0.7 t\n0.7 0.85 ɐ\n0.85 1.3 sil\n";

/// Derived once for the suite: 2 noise-free recordings at 250 Hz.
struct Derived {
  fs::path dir, model;
  test::KnownSet known = test::knownVisemes();
  Derived() {
    dir = test::scratchDir("derive-model");
    test::SynthOptions o;
    o.repetitions = 2;
    o.noise_mm = 0;
    o.rate_hz = 250;
    fs::create_directories(dir / "tracks");
    test::writeSyntheticCorpus(dir / "tracks", known, o);
    model = dir / "measured.toml";
    const auto r = test::runFala({"derive", (dir / "tracks").string(), "-o", model.string(), "--restarts",
                                  "10", "--seed", "3", "--smoothing-ms", "8"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    test::writeText(dir / "pata.lab", kPata);
  }
};

const Derived& derived() {
  static const Derived d;
  return d;
}

std::vector<std::vector<double>> csvRows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(DerivedModel, VisemesNamesTheDerivedVisemesAtTheirInstants) {
  const Derived& d = derived();
  const auto r = test::runFala({"visemes", (d.dir / "pata.lab").string(), "--model", d.model.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto model = visemes::VisemeModel::load(d.model);
  // Row per phone: start, end, phone, viseme, target_s.
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  const std::vector<std::pair<std::string, const char*>> truth = {
      {"p", "#_a"}, {"a", ""}, {"t", "a_ɐ"}, {"ɐ", ""}};
  size_t k = 0;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string start, end, phone, viseme, target;
    std::getline(cells, start, '\t');
    std::getline(cells, end, '\t');
    std::getline(cells, phone, '\t');
    std::getline(cells, viseme, '\t');
    std::getline(cells, target, '\t');
    if (phone == "sil") continue;
    ASSERT_LT(k, truth.size());
    EXPECT_EQ(phone, truth[k].first);
    const visemes::Viseme& v = model.viseme(viseme);  // throws when the name is not the model's
    EXPECT_FALSE(v.provisional) << viseme << ": a measured viseme";
    // The instant the synthetic corpus put it at (mean over the points), within 5 ms.
    const std::string group = truth[k].first;
    const test::KnownViseme* known = nullptr;
    if (*truth[k].second)
      known = &d.known.of(group, truth[k].second);
    else
      for (const auto& x : d.known.visemes)
        if (x.group == group) known = &x;
    ASSERT_NE(known, nullptr);
    const double dur = std::stod(end) - std::stod(start);
    const double mean =
        (known->instants[0] + known->instants[1] + known->instants[2] + known->instants[3]) / 4;
    EXPECT_NEAR(std::stod(target), std::stod(start) + mean * dur, 0.005) << phone << " " << viseme;
    ++k;
  }
  EXPECT_EQ(k, truth.size());
}

TEST(DerivedModel, TrajectoryPassesThroughTheDerivedTargetsAtTheirInstants) {
  const Derived& d = derived();
  const auto r = test::runFala({"trajectory", (d.dir / "pata.lab").string(), "--model", d.model.string(),
                                "--timing", "paper", "--fps", "1000"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto rows = csvRows(r.out);
  const auto model = visemes::VisemeModel::load(d.model);
  const auto track = visemes::assignVisemes(phonetics::readTranscription(d.dir / "pata.lab"), model);
  int checked = 0;
  for (const auto& seg : track) {
    if (seg.phone == "sil") continue;
    const auto& v = model.viseme(seg.viseme);
    const auto target = v.target.flat();
    // The paper's timing puts every point's knot at the viseme's instant
    // (target_s: the mean of its points' instants); eq. 1 has zero velocity
    // there, so the frame within 0.5 ms of it is within a few µm of the target.
    EXPECT_NEAR(seg.target_s, seg.start_s + v.instant * (seg.end_s - seg.start_s), 1e-9);
    EXPECT_NEAR(v.instant, (v.instants[0] + v.instants[1] + v.instants[2] + v.instants[3]) / 4, 1e-4);
    const auto k = static_cast<size_t>(std::lround(seg.target_s * 1000));
    for (int p = 0; p < 4; ++p) {
      ASSERT_LT(k, rows.size());
      ASSERT_NEAR(rows[k][0], k / 1000.0, 1e-6);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(rows[k][1 + 3 * p + a], target[3 * p + a], 0.005)
            << seg.phone << " " << seg.viseme << " P" << p + 1 << " axis " << a;
        ++checked;
      }
    }
    // And the derived target is the synthetic corpus's within 0.5 mm RMS.
    const test::KnownViseme* known = nullptr;
    if (seg.phone == "p") known = &d.known.of("p", "#_a");
    if (seg.phone == "t") known = &d.known.of("t", "a_ɐ");
    for (const auto& x : d.known.visemes)
      if (!known && x.group == seg.phone) known = &x;
    ASSERT_NE(known, nullptr) << seg.phone;
    double ss = 0;
    for (int i = 0; i < 12; ++i) ss += (target[i] - known->target[i]) * (target[i] - known->target[i]);
    EXPECT_LE(std::sqrt(ss / 12), 0.5) << seg.phone << " " << seg.viseme;
  }
  EXPECT_EQ(checked, 4 * 4 * 3);
}

TEST(DerivedModel, RenderDrawsTheDerivedMouth) {
  const Derived& d = derived();
  const fs::path wav = test::sourceDir() / "data/demo/eu-falo-papa.wav";
  const fs::path phones = test::sourceDir() / "data/demo/eu-falo-papa.TextGrid";
  auto render = [&](const std::string& model, const std::string& name) {
    const fs::path frames = d.dir / (name + "-frames");
    fs::create_directories(frames);
    const auto r = test::runFala({"render", "--audio", wav.string(), "--phones", phones.string(), "--model",
                                  model, "--fps", "10", "--size", "64x48", "-o",
                                  (d.dir / (name + ".mkv")).string(), "--frames", frames.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("model " + name), std::string::npos) << r.out;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(frames))
      if (e.path().extension() == ".png") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
  };
  const auto measured = render(d.model.string(), "measured");
  const auto cdv = render("cdv", "cdv");
  // ceil(audio duration × fps) frames.
  const media::AudioBuffer audio = media::readAudio(wav);
  const double frames = std::ceil(static_cast<double>(audio.frames()) * 10 / audio.sampleRate - 1e-9);
  EXPECT_EQ(static_cast<double>(measured.size()), frames);
  ASSERT_EQ(measured.size(), cdv.size());
  // The derived model moves the mouth otherwise than cdv: during [papa] (the
  // measured [p], [a], [ɐ]) frames differ; at the leading rest they do not.
  int differ = 0;
  for (size_t k = 0; k < measured.size(); ++k) differ += readFile(measured[k]) != readFile(cdv[k]);
  EXPECT_GT(differ, 0);
  EXPECT_EQ(readFile(measured.front()), readFile(cdv.front())) << "the first frame is the head at rest";
}

std::string protocolWithModel(const std::string& model) {
  return R"([study]
id = "measured"
title = "a derived model in a protocol"
seed = 7

[carrier]
text = "Eu falo"
transcription = "ew ˈfalʊ"

[[items]]
id = "pata"
orthography = "PATA"
transcription = "ˈpatɐ"

[speech]
source = "tts"

[noise]
snrs_db = [0]

[[conditions]]
id = "th"
kind = "talking-head"
model = ")" +
         model + R"("
fps = 10
size = "64x48"
)";
}

TEST(DerivedModel, AProtocolConditionTakesTheModelFile) {
  const Derived& d = derived();
  const fs::path dir = test::scratchDir("derive-model-protocol");
  fs::copy_file(d.model, dir / "measured.toml", fs::copy_options::overwrite_existing);
  test::writeText(dir / "p.toml", protocolWithModel("measured.toml"));
  auto build = [&] {
    const auto r =
        test::runFala({"stimuli", "build", (dir / "p.toml").string(), "-o", (dir / "out").string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
  };
  build();
  const auto manifest = nlohmann::json::parse(readFile(dir / "out" / "manifest.json"));
  ASSERT_EQ(manifest["files"].size(), 1u) << manifest.dump(1);
  const auto& row = manifest["files"][0];
  EXPECT_EQ(row["condition"], "th");
  EXPECT_EQ(row["model"], "measured.toml");
  const fs::path clip = dir / "out" / row["file"].get<std::string>();
  const std::string before = readFile(clip);
  // An edit of the model file makes the clip stale: the rebuild renders it
  // again, with the [p] of the edited model (its lower lip 3 mm lower).
  std::string text = readFile(dir / "measured.toml");
  const size_t at = text.find("name = \"p1\"");
  ASSERT_NE(at, std::string::npos) << "[p] before [a] is cdv's p1 (docs/derive.md, names)";
  const size_t target = text.find("target = [", at);
  ASSERT_NE(target, std::string::npos);
  std::vector<std::string> values;
  const size_t open = target + 10, close = text.find(']', open);
  std::istringstream in(text.substr(open, close - open));
  for (std::string v; std::getline(in, v, ',');) values.push_back(v);
  ASSERT_EQ(values.size(), 12u);
  values[7] = std::to_string(std::stod(values[7]) - 3.0);  // P3 y
  std::string joined;
  for (size_t i = 0; i < values.size(); ++i) joined += (i ? ", " : "") + values[i];
  text.replace(open, close - open, joined);
  test::writeText(dir / "measured.toml", text);
  build();
  EXPECT_NE(readFile(clip), before) << "the clip was not rebuilt after its model file changed";
}

TEST(DerivedModel, AProtocolWithABadModelStopsBeforeAnyWork) {
  const Derived& d = derived();
  const fs::path dir = test::scratchDir("derive-model-bad-protocol");
  std::string text = readFile(d.model);
  text.replace(text.find("[[visemes]]"), 11, "[[visemes]\n");
  test::writeText(dir / "bad.toml", text);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bad.toml", (dir / "bad.toml").string()},                          // malformed: names the model file
      {"missing.toml", (dir / "missing.toml").string()},                  // not there: names it
      {"measured", "expected \"cdv\", \"civ\" or a viseme model file"}};  // neither
  for (const auto& [model, named] : cases) {
    test::writeText(dir / "p.toml", protocolWithModel(model));
    const auto r =
        test::runFala({"stimuli", "build", (dir / "p.toml").string(), "-o", (dir / "out").string()});
    EXPECT_EQ(r.exitCode, 2) << model << ": " << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << model << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "speech")) << model << ": speech made before the model was read";
  }
}

TEST(DerivedModel, AMalformedModelFileIsNamed) {
  const Derived& d = derived();
  const fs::path bad = d.dir / "bad.toml";
  std::string text = readFile(d.model);
  text.replace(text.find("[[visemes]]"), 11, "[[visemes]\n");  // a broken table header
  test::writeText(bad, text);
  for (const char* command : {"visemes", "trajectory"}) {
    const auto r = test::runFala({command, (d.dir / "pata.lab").string(), "--model", bad.string()});
    EXPECT_EQ(r.exitCode, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find(bad.string()), std::string::npos) << command << ": " << r.err;
  }
  const auto missing = test::runFala(
      {"visemes", (d.dir / "pata.lab").string(), "--model", (d.dir / "no-such-model.toml").string()});
  EXPECT_EQ(missing.exitCode, 2) << missing.err;
  EXPECT_NE(missing.err.find("no-such-model.toml"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace fala
