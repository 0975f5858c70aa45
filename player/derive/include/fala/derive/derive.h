// Visemes from measured motion (§IV): per-token targets and instants, per-context
// means, K-means clusters per homophene group, a viseme model file in the
// format of data/visemes/cdv.toml, the TMJ fit and a report. docs/derive.md.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fala/derive/clustering.h"
#include "fala/derive/tmj_fit.h"
#include "fala/derive/tracks.h"
#include "fala/phonetics/phone.h"
#include "fala/visemes/viseme.h"

namespace fala::derive {

struct DeriveOptions {
  int restarts = 40;  ///< K-means runs per K (§IV)
  int kMin = 1;
  int kMax = 6;
  uint64_t seed = 1;
  std::string baseModel = "cdv";                  ///< groups, contexts and rules come from it (name or file)
  std::optional<std::pair<double, double>> rest;  ///< rest interval, s; default the leading pause
  double oneCluster_mm = 0.5;  ///< a group is one viseme when its contexts stay this close (RMS/coord)
  TrackOptions tracks;
  double smoothing_s = 0.02;  ///< half-width of the Savitzky–Golay fits that find the stops
};

/// How well a stop at each instant fits one token's track (the stop model's
/// residual along the dominant direction, in units of the noise variance,
/// less its minimum) on a grid from `start_s` in steps of `step_s`; per-context
/// instants pool these (docs/derive.md, method step 2).
struct StopProfile {
  double start_s = 0, step_s = 0;
  std::vector<float> excess;
};

/// The target of one phone token (§IV step 1).
struct TokenTarget {
  size_t recording = 0;
  size_t phoneIndex = 0;
  std::string phone;
  std::string group;
  std::string context;  ///< Table I key ("a_ɐ"), "L|R" group names around a vowel, or ""
  double start_s = 0, end_s = 0;
  std::array<bool, 4> found{};            ///< per point: a zero-velocity instant was found
  std::array<double, 4> instant_s{};      ///< per point
  std::array<double, 4> instantNorm{};    ///< (instant − start) / duration
  std::array<glm::dvec3, 4> direction{};  ///< dominant direction (unit, head frame)
  visemes::Posture target;                ///< mm from rest, head frame
  std::array<StopProfile, 4> profile;     ///< per point, around the instant
  std::string excluded;                   ///< why it is not used (empty: used)
};

/// The tokens of one context together (§IV step 2): interquartile means
/// (robust to a token whose stop was taken from a neighbour) where the paper
/// takes plain means.
struct ContextMean {
  std::string group;
  std::string context;
  int count = 0;
  visemes::Posture mean;               ///< interquartile mean target per coordinate
  std::array<double, 12> spread_mm{};  ///< standard deviation per coordinate (0 for one token)
  std::array<double, 4> instant{};     ///< interquartile mean normalised instant per point
  std::array<double, 4> instantSpread{};
};

/// One derived viseme (a cluster, §IV step 3).
struct DerivedViseme {
  std::string name;
  std::string group;
  std::string kind;
  std::vector<std::string> contexts;
  int tokens = 0;
  visemes::Posture target;
  std::array<double, 4> instants{};
  double instant = 0;
  std::string matchedPaperViseme;  ///< base viseme whose contexts it matches; empty: generated name
  visemes::Viseme::Contact contact = visemes::Viseme::Contact::None;
};

struct GroupResult {
  std::string group;
  std::string kind;
  std::vector<ContextMean> contexts;
  ClusterSearch search;
  std::vector<DerivedViseme> visemes;
  std::map<std::string, std::string> contextViseme;  ///< context → viseme name (measured and filled)
  std::map<std::string, std::string> filled;         ///< context → why (not measured)
  std::vector<std::string> notes;
};

struct Recording {
  std::filesystem::path tracksFile;
  std::filesystem::path transcriptionFile;
  Tracks tracks;
  phonetics::Transcription transcription;
  double rest0_s = 0, rest1_s = 0;
  std::array<glm::dvec3, 4> restPosition{};  ///< absolute, head frame, mm
  size_t tokens = 0, used = 0;
};

struct DeriveResult {
  std::vector<Recording> recordings;
  std::vector<TokenTarget> tokens;
  std::vector<GroupResult> groups;
  TmjFit tmj;
  DeriveOptions options;
  std::string baseModelName;
  std::filesystem::path baseModelPath;
};

/// The pairs (tracks CSV, transcription with the same base name) in a folder;
/// InputError naming the file when a CSV has no transcription.
std::vector<std::pair<std::filesystem::path, std::filesystem::path>> findRecordings(
    const std::filesystem::path& dir);

/// Reads one recording: tracks, transcription, checks that the transcription
/// covers the tracks, the rest posture and head-motion removal.
Recording readRecording(const std::filesystem::path& tracksFile, const std::filesystem::path& transcription,
                        const DeriveOptions& options);

/// Per-token targets of one recording (§IV step 1), appended to `out`.
void tokenTargets(const Recording& recording, size_t index, const visemes::VisemeModel& base,
                  const DeriveOptions& options, std::vector<TokenTarget>& out);

/// The whole method over recordings already read.
DeriveResult deriveVisemes(std::vector<Recording> recordings, const DeriveOptions& options);

/// Everything in a folder (findRecordings + readRecording + deriveVisemes).
DeriveResult deriveFolder(const std::filesystem::path& dir, const DeriveOptions& options);

/// The model file (format of data/visemes/cdv.toml; loads with VisemeModel::load).
std::string modelToml(const DeriveResult& result, const std::string& modelName);

/// "<model stem>.tmj.json": the TMJ centre as a head-landmarks fragment (docs/derive.md).
std::string tmjJson(const DeriveResult& result);

/// derive.json, the plots (PNG and SVG) into `dir`.
void writeReport(const DeriveResult& result, const std::filesystem::path& dir);

/// The JSON of everything (derive.json).
std::string reportJson(const DeriveResult& result);

}  // namespace fala::derive
