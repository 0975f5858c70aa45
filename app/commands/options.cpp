#include "commands/options.h"

#include <charconv>
#include <cmath>

#include "fala/core/error.h"
#include "fala/phonetics/transcription_io.h"

namespace fala::cli {

static bool parseDouble(std::string_view s, double& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

double parseFps(const std::string& text, const std::string& option) {
  double value = 0;
  bool ok = false;
  if (const size_t slash = text.find('/'); slash != std::string::npos) {
    double num = 0, den = 0;
    ok = parseDouble(std::string_view(text).substr(0, slash), num) &&
         parseDouble(std::string_view(text).substr(slash + 1), den) && den != 0;
    value = ok ? num / den : 0;
  } else {
    ok = parseDouble(text, value);
  }
  if (!ok || !std::isfinite(value) || value <= 0 || value > 1000) {
    throw InputError({"", 0, option},
                     "expected a frame rate such as 30, 29.97 or 30000/1001, got '" + text + "'");
  }
  return value;
}

visemes::VisemeModel loadModel(const std::string& nameOrPath) {
  if (nameOrPath.find('/') != std::string::npos || nameOrPath.ends_with(".toml")) {
    return visemes::VisemeModel::load(nameOrPath);
  }
  if (nameOrPath != "cdv" && nameOrPath != "civ") {
    throw InputError({"", 0, "--model"}, "unknown viseme model '" + nameOrPath +
                                             "': expected cdv (context-dependent), civ (context-independent) "
                                             "or the path of a model file (.toml)");
  }
  return visemes::VisemeModel::builtin(nameOrPath);
}

void addHeadOptions(CLI::App& cmd, HeadOptions& o) {
  cmd.add_option("--head", o.head, "A glTF head (.glb/.gltf) with landmarks, or 'default'")
      ->capture_default_str();
  cmd.add_option("--landmarks", o.landmarks, "Landmarks JSON for the head (default: sidecar or glTF extras)");
  cmd.add_option("-m,--model", o.model, "Viseme model: cdv, civ, or a model file")->capture_default_str();
  cmd.add_option("--phone-tier", o.phoneTier, "TextGrid tier with the phones");
  addTimingOption(cmd, o.timing);
}

void addLifeOptions(CLI::App& cmd, LifeOptions& o) {
  cmd.add_option("--face-life", o.faceLife,
                 "Blinks, gaze shifts, head micro-motion: off, on, or a list such as blinks,gaze\n"
                 "(seeded, deterministic; docs/face-life.md)")
      ->capture_default_str();
  cmd.add_option("--life-seed", o.lifeSeed, "Seed of the face-life schedule")->capture_default_str();
  cmd.add_option("--camera", o.camera, "Camera preset: full, lower or three-quarter (docs/render.md)")
      ->capture_default_str();
}

motion::FaceLifeOptions parseFaceLife(const std::string& text, uint64_t seed, const std::string& key) {
  motion::FaceLifeOptions o;
  o.seed = seed;
  if (text == "off" || text.empty()) return o;
  if (text == "on") {
    o.blinks = o.gaze = o.headMotion = true;
    return o;
  }
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    if (item == "blinks")
      o.blinks = true;
    else if (item == "gaze")
      o.gaze = true;
    else if (item == "head")
      o.headMotion = true;
    else
      throw InputError({"", 0, key},
                       "expected off, on, or a comma list of blinks, gaze, head; got '" + text + "'");
    start = comma + 1;
  }
  return o;
}

motion::TrajectoryOptions trajectoryOptions(const std::string& timing, const visemes::VisemeModel& model) {
  motion::TrajectoryOptions t;
  t.timing = motion::parseTiming(timing, "--timing");
  t.restLipGap_mm = model.restLipGap_mm();
  return t;
}

Utterance readUtterance(const std::string& transcription, const std::string& phoneTier,
                        const std::string& model, const std::string& timing) {
  phonetics::ReadOptions read;
  read.phoneTier = phoneTier;
  phonetics::Transcription t = phonetics::readTranscription(transcription, read);
  visemes::VisemeModel m = loadModel(model);
  visemes::VisemeTrack track = visemes::assignVisemes(t, m);
  return Utterance{std::move(t), std::move(m), std::move(track), timing};
}

motion::TrajectoryOptions Utterance::trajectoryOptions() const {
  return cli::trajectoryOptions(timing, model);
}

motion::FiducialTrajectory Utterance::trajectory() const {
  return motion::FiducialTrajectory::build(track, trajectoryOptions());
}

void addSamplesOption(CLI::App& cmd, int& samples) {
  cmd.add_option("--samples", samples,
                 "Anti-aliasing: MSAA samples per pixel (1 = off; 2, 4 … up to what the GL offers,\n"
                 "4 on llvmpipe). Costs draw time: docs/render.md \"Anti-aliasing\"")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
}

void addTimingOption(CLI::App& cmd, std::string& timing) {
  cmd.add_option("--timing", timing,
                 "Trajectory timing: physiological (contacts held, speeds within human limits;\n"
                 "docs/trajectories.md) or paper (eq. 1 between the visemes' instants, as §IV)")
      ->capture_default_str();
}

}  // namespace fala::cli
