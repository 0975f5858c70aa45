// Option helpers shared by several subcommands.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "fala/motion/face_life.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/phone.h"
#include "fala/visemes/viseme.h"

namespace fala::cli {

/// A frame rate from "30", "29.97" or "30000/1001"; InputError naming the
/// option otherwise.
double parseFps(const std::string& text, const std::string& option = "--fps");

/// A viseme model by name ("cdv", "civ") or by path to a model file (*.toml).
visemes::VisemeModel loadModel(const std::string& nameOrPath);

/// What the talking-head commands (render, preview) share: the head, its
/// landmarks, the viseme model and the TextGrid tier with the phones.
struct HeadOptions {
  std::string head = "default";
  std::string landmarks;
  std::string model = "cdv";
  std::string phoneTier;
  std::string timing = "physiological";
  int samples = 1;  ///< --samples: MSAA samples per pixel, 1 = off
};

/// --face-life, --life-seed and --camera of render and preview (docs/face-life.md, docs/render.md).
struct LifeOptions {
  std::string faceLife = "off";  ///< off, on, or a comma list of blinks, gaze, head
  uint64_t lifeSeed = 1;
  std::string camera = "full";  ///< full, lower, three-quarter
};
void addLifeOptions(CLI::App& cmd, LifeOptions& o);
/// "off" | "on" | "blinks,gaze,head" (any subset) → options; InputError naming `key` otherwise.
motion::FaceLifeOptions parseFaceLife(const std::string& text, uint64_t seed,
                                      const std::string& key = "--face-life");
/// Adds --samples (MSAA samples per pixel, 1 = off, the default) to `cmd`, bound to `samples`.
void addSamplesOption(CLI::App& cmd, int& samples);

/// --timing: "physiological" (default) or "paper"; InputError otherwise.
motion::TrajectoryOptions trajectoryOptions(const std::string& timing, const visemes::VisemeModel& model);

/// What the commands that turn a timed transcription into trajectories share
/// (trajectory, articulation, animate): the phones (TextGrid tier `phoneTier`
/// when given), the viseme model by name or file (loadModel), its viseme
/// track, and the --timing text, parsed only when a trajectory is built.
struct Utterance {
  phonetics::Transcription transcription;
  visemes::VisemeModel model;
  visemes::VisemeTrack track;
  std::string timing;
  motion::TrajectoryOptions trajectoryOptions() const;  ///< InputError naming --timing
  motion::FiducialTrajectory trajectory() const;
};
Utterance readUtterance(const std::string& transcription, const std::string& phoneTier,
                        const std::string& model, const std::string& timing);

/// Adds --timing to `cmd`, bound to `timing`.
void addTimingOption(CLI::App& cmd, std::string& timing);

/// Adds --head, --landmarks, -m/--model, --phone-tier and --timing to `cmd`, bound to `o`.
void addHeadOptions(CLI::App& cmd, HeadOptions& o);

}  // namespace fala::cli
