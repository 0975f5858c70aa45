#include "commands/options.h"

#include <charconv>
#include <cmath>

#include "fala/core/error.h"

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

motion::TrajectoryOptions trajectoryOptions(const std::string& timing, const visemes::VisemeModel& model) {
  motion::TrajectoryOptions t;
  t.timing = motion::parseTiming(timing, "--timing");
  t.restLipGap_mm = model.restLipGap_mm();
  return t;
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
