// `fala articulation <transcription> -o report/`: how the talking head moves
// in time for any transcription and viseme model (docs/articulation.md):
// articulation.json with the figures, articulation.png/.svg with the plot.
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "fala/compose/talking_head.h"
#include "fala/core/files.h"
#include "fala/core/version.h"
#include "fala/face/face_rig.h"
#include "fala/face/lip_contact.h"
#include "fala/motion/articulation_report.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/plots/articulation_plot.h"

#include "commands/options.h"
#include "commands/registry.h"

namespace fala::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Options : HeadOptions {
  std::string transcription, out, fps = "30";
};

struct MeshFigures {
  int frames = 0, interpenetrating = 0;
  double maxOverlap_mm = 0, at_s = 0;
};

// Every video frame deformed on the head: the lips' largest vertical overlap.
MeshFigures measureMesh(const Options& o, const motion::FiducialTrajectory& tr, double end_s, double fps,
                        double restGap_mm) {
  const compose::Head head =
      compose::loadHead(o.head, o.landmarks.empty() ? std::nullopt : std::optional<fs::path>(o.landmarks));
  face::RigOptions ro;
  ro.sourceName = head.name;
  ro.restLipGap_mm = restGap_mm;
  const face::FaceRig rig(head.mesh, head.landmarks, ro);
  face::HeadMesh deformed;
  MeshFigures m;
  for (int64_t k = 0; motion::frameTime(k, fps) <= end_s; ++k, ++m.frames) {
    rig.deform(tr.at(motion::frameTime(k, fps)), deformed);
    const double overlap = face::lipOverlap_mm(rig, deformed);
    if (overlap > m.maxOverlap_mm) m.maxOverlap_mm = overlap, m.at_s = motion::frameTime(k, fps);
    m.interpenetrating += overlap > 0.1;
  }
  return m;
}

json opt(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

json pointsJson(const motion::ArticulationFigures& f, const motion::ArticulationLimits& l) {
  json a = json::array();
  for (int p = 0; p < visemes::kFiducialCount; ++p) {
    const auto& pf = f.points[static_cast<size_t>(p)];
    const double limit = l.maxSpeed_mm_s[static_cast<size_t>(p)];
    int over = 0;
    for (double v : pf.transitionPeaks_mm_s) over += v > limit * (1 + 1e-6);
    a.push_back({{"point", "P" + std::to_string(p + 1)},
                 {"peak_speed_mm_s", pf.peakSpeed_mm_s},
                 {"peak_speed_at_s", pf.peakSpeedAt_s},
                 {"peak_speed_phone", pf.peakSpeedPhone},
                 {"peak_acceleration_mm_s2", pf.peakAcceleration_mm_s2},
                 {"peak_acceleration_at_s", pf.peakAccelerationAt_s},
                 {"transitions", pf.transitionPeaks_mm_s.size()},
                 {"transition_peak_p99_mm_s", pf.transitionP99_mm_s},
                 {"speed_limit_mm_s", limit},
                 {"transitions_over_limit", over}});
  }
  return a;
}

json contactsJson(const motion::ArticulationFigures& f) {
  json a = json::array();
  for (const auto& c : f.contacts)
    a.push_back({{"phone", c.phone},
                 {"viseme", c.viseme},
                 {"kind", c.kind},
                 {"start_s", c.start_s},
                 {"end_s", c.end_s},
                 {"share_in_contact", c.shareInContact},
                 {"contact_onset_offset_s", opt(c.onsetOffset_s)},
                 {"release_offset_s", opt(c.releaseOffset_s)},
                 {"released", c.releasedInto},
                 {"closed_from_rest", c.closedFromRest},
                 {"frames", c.frames},
                 {"closed_frames", c.closedFrames}});
  return a;
}

double phonesPerSecond(const visemes::VisemeTrack& track) {
  int n = 0;
  double first = -1, last = 0;
  for (const auto& s : track) {
    if (s.phone == phonetics::kPause) continue;
    ++n;
    if (first < 0) first = s.start_s;
    last = s.end_s;
  }
  return n && last > first ? n / (last - first) : 0.0;
}

void run(const Options& o) {
  const double fps = parseFps(o.fps);
  const Utterance u = readUtterance(o.transcription, o.phoneTier, o.model, o.timing);
  const visemes::VisemeModel& model = u.model;
  const visemes::VisemeTrack& track = u.track;
  const motion::TrajectoryOptions to = u.trajectoryOptions();
  const auto tr = motion::FiducialTrajectory::build(track, to);
  motion::ArticulationOptions ao;
  ao.fps = fps;
  ao.restLipGap_mm = model.restLipGap_mm();
  const motion::ArticulationFigures f = motion::measureArticulation(tr, track, ao);
  std::optional<MeshFigures> mesh;
  if (o.head != "none") mesh = measureMesh(o, tr, track.back().end_s, fps, model.restLipGap_mm());
  const motion::ArticulationLimits& limits = motion::ArticulationLimits::builtin();
  json j = {{"fala_version", versionLine()},
            {"transcription", o.transcription},
            {"model", model.name()},
            {"timing", std::string(motion::timingName(to.timing))},
            {"limits", limits.source},
            {"fps", fps},
            {"sample_rate_hz", ao.sampleRate_hz},
            {"contact_tolerance_mm", ao.contactTolerance_mm},
            {"duration_s", f.duration_s},
            {"phones_per_s", phonesPerSecond(track)},
            {"points", pointsJson(f, limits)},
            {"contacts", contactsJson(f)},
            {"shortest_transition_s", f.shortestTransition_s},
            {"median_transition_s", f.medianTransition_s},
            {"max_frame_aperture_change_mm", f.maxFrameApertureChange_mm},
            {"max_frame_aperture_change_at_s", f.maxFrameApertureChangeAt_s}};
  j["mesh"] = mesh ? json{{"head", o.head},
                          {"frames", mesh->frames},
                          {"max_lip_overlap_mm", mesh->maxOverlap_mm},
                          {"max_lip_overlap_at_s", mesh->at_s},
                          {"interpenetrating_frames", mesh->interpenetrating}}
                   : json(nullptr);
  fs::create_directories(o.out);
  const std::string title = fs::path(o.transcription).filename().string() + " - model " + model.name() +
                            ", " + std::string(motion::timingName(to.timing)) + " timing";
  plots::plotArticulation(tr, track, ao, fs::path(o.out) / "articulation.png", title);
  plots::plotArticulation(tr, track, ao, fs::path(o.out) / "articulation.svg", title);
  writeFileAtomic(fs::path(o.out) / "articulation.json", j.dump(2) + "\n");
  std::printf(
      "%s: %.1f phones/s, %s timing; peak speed P1 %.0f, P2 %.0f, P3 %.0f, P4 %.0f mm/s; "
      "largest aperture change per frame %.2f mm; %zu contact segment(s)",
      o.transcription.c_str(), phonesPerSecond(track), std::string(motion::timingName(to.timing)).c_str(),
      f.points[0].peakSpeed_mm_s, f.points[1].peakSpeed_mm_s, f.points[2].peakSpeed_mm_s,
      f.points[3].peakSpeed_mm_s, f.maxFrameApertureChange_mm, f.contacts.size());
  if (mesh) std::printf("; lip overlap in the mesh at most %.2f mm", mesh->maxOverlap_mm);
  std::printf("\nwrote %s/articulation.json, articulation.png, articulation.svg\n", o.out.c_str());
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("articulation",
                         "Measure how the talking head moves for a transcription (docs/articulation.md):\n"
                         "peak speed and acceleration of P1..P4, how each [p b m] and [f v] holds its\n"
                         "contact against the acoustic boundaries, the shortest transition, the largest\n"
                         "lip-aperture change between two video frames, and lip interpenetration in the\n"
                         "deformed head. Writes articulation.json and a plot (PNG, SVG) into the folder.");
  cmd->add_option("transcription", o->transcription, "TextGrid, HTK/MFA .lab, or phone-duration text")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out, "Report folder (created)")->required();
  cmd->add_option("--fps", o->fps, "Video rate of the per-frame figures")->capture_default_str();
  addHeadOptions(*cmd, *o);
  cmd->callback([o] { run(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
