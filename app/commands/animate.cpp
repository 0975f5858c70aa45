// `fala animate <transcription> --format …`: fala's coarticulated animation
// for other tools (docs/animate.md): per-frame ARKit blendshape weights solved
// on an ARKit-rigged head (Live Link Face CSV or JSON), or the viseme track as
// Rhubarb-style TSV or JSON.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "fala/compose/talking_head.h"
#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/face/arkit_rig.h"
#include "fala/face/head_animator.h"
#include "fala/motion/face_life.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/transcription_io.h"

#include "commands/options.h"
#include "commands/registry.h"

namespace fala::cli {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;

struct Options : LifeOptions {
  std::string transcription, format, out = "-", fps = "30", model = "cdv", phoneTier;
  std::string timing = "physiological", head, landmarks;
};

std::string number(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Live Link Face's timecode HH:MM:SS:FF.mmm: FF the frame within the second
// (at the nominal integer rate), .mmm the sub-frame fraction (0 here: fala's
// frames fall on frame boundaries).
std::string timecode(int64_t k, const media::FrameRate& fps) {
  const auto nominal = static_cast<int64_t>(std::llround(fps.fps()));
  const int64_t seconds = k / nominal, frame = k % nominal;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld:%02lld.000", static_cast<long long>(seconds / 3600),
                static_cast<long long>(seconds / 60 % 60), static_cast<long long>(seconds % 60),
                static_cast<long long>(frame));
  return buf;
}

struct ArkitFrames {
  std::vector<face::ArkitWeights> weights;
  std::vector<double> error_mm;  ///< per frame, RMS over the fiducials
  std::vector<motion::FaceLifeFrame> life;
  face::FiducialErrorStats stats;
};

ArkitFrames solveFrames(const face::ArkitRig& rig, const motion::FiducialTrajectory& trajectory,
                        const motion::FaceLifeSchedule& life, const media::FrameRate& fps, int64_t count) {
  ArkitFrames out;
  face::ArkitWeights previous{};
  for (int64_t k = 0; k < count; ++k) {
    const double t = fps.frameTime_s(k);
    const face::ArkitSolve s = rig.solve(trajectory.at(t), k ? &previous : nullptr);
    previous = s.weights;
    face::ArkitWeights w = s.weights;
    const motion::FaceLifeFrame lf = life.at(t);
    if (life.options().any()) face::setArkitEyeWeights(lf, w);
    out.weights.push_back(w);
    out.error_mm.push_back(s.rms_mm);
    out.life.push_back(lf);
    ++out.stats.frames;
    out.stats.sumSquares_mm2 += s.rms_mm * s.rms_mm;
    out.stats.worstFrame_mm = std::max(out.stats.worstFrame_mm, s.rms_mm);
  }
  return out;
}

std::string arkitCsv(const ArkitFrames& f, const media::FrameRate& fps) {
  const auto& columns = face::liveLinkCsvColumns();
  std::string text = "Timecode,BlendShapeCount";
  for (std::string_view c : columns) text += "," + std::string(c);
  text += "\n";
  std::array<int, 52> shapeOf{};
  for (int c = 0; c < face::kArkitShapeCount; ++c) shapeOf[c] = face::arkitShapeIndex(columns[c]);
  for (size_t k = 0; k < f.weights.size(); ++k) {
    text += timecode(static_cast<int64_t>(k), fps) + "," + std::to_string(columns.size());
    for (int c = 0; c < face::kArkitShapeCount; ++c) text += "," + number(f.weights[k][shapeOf[c]], 6);
    // Head yaw, pitch, roll and each eye's yaw, pitch, roll: radians (docs/animate.md).
    const motion::FaceLifeFrame& l = f.life[k];
    const double rest[9] = {l.headRotation_rad.y, l.headRotation_rad.x, l.headRotation_rad.z,
                            l.gazeYaw_rad,        l.gazePitch_rad,      0.0,
                            l.gazeYaw_rad,        l.gazePitch_rad,      0.0};
    for (double v : rest) text += "," + number(v, 6);
    text += "\n";
  }
  return text;
}

std::string arkitJson(const ArkitFrames& f, const media::FrameRate& fps, const Options& o,
                      const face::ArkitRig& rig) {
  Json j;
  j["format"] = "fala-arkit";
  j["version"] = 1;
  j["fps"] = fps.fps();
  j["head"] = fs::path(o.head).filename().string();
  j["transcription"] = fs::path(o.transcription).filename().string();
  j["model"] = o.model;
  j["shapes"] = Json::array();
  for (std::string_view n : face::arkitShapeNames()) j["shapes"].push_back(std::string(n));
  j["solved_shapes"] = Json::array();
  for (int i : rig.solvedShapes()) j["solved_shapes"].push_back(std::string(face::arkitShapeNames()[i]));
  j["face_life"] = motion::describe(parseFaceLife(o.faceLife, o.lifeSeed));
  j["fiducial_error_rms_mm"] = f.stats.rms_mm();
  j["fiducial_error_worst_frame_mm"] = f.stats.worstFrame_mm;
  Json frames = Json::array();
  for (size_t k = 0; k < f.weights.size(); ++k) {
    Json w = Json::array();
    for (double v : f.weights[k]) w.push_back(std::round(v * 1e6) / 1e6);
    frames.push_back({{"t_s", fps.frameTime_s(static_cast<int64_t>(k))},
                      {"weights", w},
                      {"fiducial_error_mm", std::round(f.error_mm[k] * 1e4) / 1e4}});
  }
  j["frames"] = frames;
  return j.dump(1) + "\n";
}

// Consecutive segments with the same viseme merged; (start, end, viseme).
struct Cue {
  double start_s, end_s;
  std::string viseme;
};
std::vector<Cue> cues(const visemes::VisemeTrack& track) {
  std::vector<Cue> out;
  for (const visemes::VisemeSegment& s : track) {
    if (!out.empty() && out.back().viseme == s.viseme && std::abs(out.back().end_s - s.start_s) < 1e-9)
      out.back().end_s = s.end_s;
    else
      out.push_back({s.start_s, s.end_s, s.viseme});
  }
  return out;
}

std::string rhubarbTsv(const std::vector<Cue>& c) {
  std::string text;
  for (const Cue& cue : c) text += number(cue.start_s, 3) + "\t" + cue.viseme + "\n";
  if (!c.empty()) text += number(c.back().end_s, 3) + "\trest\n";  // Rhubarb closes with its idle shape
  return text;
}

std::string rhubarbJson(const std::vector<Cue>& c, const Options& o, double duration_s) {
  Json j;
  j["metadata"] = {{"transcription", fs::path(o.transcription).filename().string()},
                   {"duration", std::round(duration_s * 1000) / 1000},
                   {"model", o.model},
                   {"generator", "fala animate"}};
  j["mouthCues"] = Json::array();
  for (const Cue& cue : c)
    j["mouthCues"].push_back({{"start", std::round(cue.start_s * 1000) / 1000},
                              {"end", std::round(cue.end_s * 1000) / 1000},
                              {"value", cue.viseme}});
  return j.dump(2) + "\n";
}

void run(const Options& o) {
  const bool arkit = o.format == "arkit-csv" || o.format == "json";
  if (!arkit && o.format != "rhubarb-tsv" && o.format != "rhubarb-json")
    throw InputError({"", 0, "--format"},
                     "expected arkit-csv, json, rhubarb-tsv or rhubarb-json; got '" + o.format + "'");
  if (arkit && o.head.empty())
    throw InputError({"", 0, "--head"},
                     "--format " + o.format +
                         " solves ARKit weights on a head: give --head, a glTF head with the 52 ARKit "
                         "blendshapes and its landmarks (docs/arkit.md)");
  // The head first: a missing or bad head or landmarks file is reported before any other work.
  std::optional<compose::Head> head;
  if (arkit)
    head =
        compose::loadHead(o.head, o.landmarks.empty() ? std::nullopt : std::optional<fs::path>(o.landmarks));
  const media::FrameRate fps = media::FrameRate::fromDouble(parseFps(o.fps));
  const Utterance u = readUtterance(o.transcription, o.phoneTier, o.model, o.timing);
  const phonetics::Transcription& t = u.transcription;
  const visemes::VisemeTrack& track = u.track;
  std::string text;
  if (arkit) {
    face::ArkitRigOptions ao;
    ao.rig.sourceName = o.head;
    const face::ArkitRig rig(head->mesh, head->landmarks, ao);
    const auto trajectory = u.trajectory();
    const int64_t count = motion::framesCovering(t.end_s(), fps.fps());
    const auto life = motion::FaceLifeSchedule::build(parseFaceLife(o.faceLife, o.lifeSeed), t.end_s());
    const ArkitFrames frames = solveFrames(rig, trajectory, life, fps, count);
    text = o.format == "json" ? arkitJson(frames, fps, o, rig) : arkitCsv(frames, fps);
    std::fprintf(stderr, "animate: %lld frames, fiducial error %.3f mm RMS, worst frame %.3f mm\n",
                 static_cast<long long>(count), frames.stats.rms_mm(), frames.stats.worstFrame_mm);
  } else {
    const std::vector<Cue> c = cues(track);
    text = o.format == "rhubarb-tsv" ? rhubarbTsv(c) : rhubarbJson(c, o, t.end_s());
  }
  if (o.out == "-")
    std::fwrite(text.data(), 1, text.size(), stdout);
  else
    writeFileAtomic(o.out, text);
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "animate",
      "Export fala's animation for other tools (docs/animate.md): per-frame ARKit blendshape weights\n"
      "solved on an ARKit-rigged --head (arkit-csv: Live Link Face's CSV; json), or the viseme track\n"
      "as Rhubarb-style cues (rhubarb-tsv, rhubarb-json).");
  cmd->add_option("transcription", o->transcription, "TextGrid, HTK/MFA .lab, or phone-duration text")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--format", o->format, "arkit-csv, json, rhubarb-tsv or rhubarb-json")->required();
  cmd->add_option("-o,--out", o->out, "Output file ('-' for standard output)")->capture_default_str();
  cmd->add_option("--head", o->head, "ARKit-rigged glTF head (arkit-csv, json)");
  cmd->add_option("--landmarks", o->landmarks,
                  "Landmarks JSON for the head (default: sidecar or glTF extras)");
  cmd->add_option("--fps", o->fps, "Frame rate: 30, 29.97 or 30000/1001")->capture_default_str();
  cmd->add_option("-m,--model", o->model, "Viseme model: cdv, civ, or a model file")->capture_default_str();
  cmd->add_option("--phone-tier", o->phoneTier, "TextGrid tier with the phones");
  addTimingOption(*cmd, o->timing);
  cmd->add_option("--face-life", o->faceLife,
                  "Blinks and gaze into the eye weights: off, on, or blinks,gaze,head")
      ->capture_default_str();
  cmd->add_option("--life-seed", o->lifeSeed, "Seed of the face-life schedule")->capture_default_str();
  cmd->callback([o] { run(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
