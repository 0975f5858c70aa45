// The whole analysis of a study and its report folder (CSV tables,
// results.json, plots, index.html). Every part that can run runs; what was
// skipped is listed in results.json ("skipped") with the reason.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fala/analysis/adaptive_srt.h"
#include "fala/analysis/confusions.h"
#include "fala/analysis/design.h"
#include "fala/analysis/glmm.h"
#include "fala/analysis/psychometric.h"
#include "fala/analysis/significance.h"
#include "fala/analysis/tables.h"
#include "fala/analysis/trials.h"

namespace fala::analysis {

/// What a study's protocol says about its conditions and items. The command
/// reads it from the protocol file (analysis does not parse protocols).
struct ProtocolInfo {
  std::string source;     ///< the protocol file
  std::string hash;       ///< sha256 of its bytes
  bool verified = false;  ///< the hash equals the study database's protocol_hash
  /// (id, kind) in protocol order; kind is "audio-only", "video" or "talking-head".
  std::vector<std::pair<std::string, std::string>> conditions;
  /// item id → its phones in IPA without stress marks ("lhalha" → "ʎaʎɐ"), for the phonetic features.
  std::map<std::string, std::string> item_phones;
  int items = 0;  ///< answer buttons besides "none of the above"
};

struct AnalysisOptions {
  /// Reference condition. Empty: the protocol's (first) audio-only condition, else the first in byte order.
  std::string reference;
  /// Condition whose gain the talking heads' gains are shares of. Empty: the protocol's video condition, else
  /// "AV".
  std::string real_video;
  /// Guess rate γ of the audio-only psychometric fits. Empty: 1/(items + 1) of the protocol, else 1/28.
  std::optional<double> chance;
  std::optional<ProtocolInfo> protocol;
  int bootstrap_resamples = 2000;
  /// Percent correct of the psychometric speech reception threshold (SRT) and the benefit, in (0, 100).
  double srt_percent = 50.0;
  uint64_t seed = 1;         ///< bootstrap seeds derive from it
  bool tables_only = false;  ///< only the descriptive tables (the benchmark's baseline)
  bool plots = true;         ///< PNG/SVG plots and index.html
  bool glmm = true;          ///< fit the GLMMs (the slowest part)
  /// Analyse simulated subjects' trials (sessions.mode "simulated") too; by default only real ones.
  bool include_simulated = false;
  /// Analyse trials whose playback was faulty (Trial::playback_fault) too; by default they are left out.
  bool include_faulty_playback = false;
};

/// Trials with a faulty playback of one subject in one condition.
struct FaultyPlaybackCount {
  std::string subject, condition;
  size_t trials = 0;
};

struct Analysis {
  std::string source;
  std::string format;                ///< of the input: "csv", "study-db" or "generated"
  std::optional<StudyRecord> study;  ///< from a study database
  AnalysisOptions options;           ///< as resolved: reference, real_video and chance filled in
  std::string reference_from;        ///< how the reference was chosen
  bool reference_present = true;     ///< false: the reference is not in the data (its comparisons skipped)
  Design design;
  Tables tables;
  PairedTests paired;
  std::optional<GlmmAnalysis> glmm;
  std::vector<PsychometricFit> psychometric;
  std::optional<ConfusionAnalysis> confusions;  ///< when every trial has a response
  /// Adaptive procedures: SRTs from the tracks, benefits and their tests
  /// (then the per-SNR tests, the GLMM, the psychometric fits and the confusions are not run).
  std::optional<AdaptiveAnalysis> adaptive;
  std::vector<std::string> skipped;      ///< analyses or parts not run, with the reason
  bool contains_simulated = false;       ///< simulated subjects' trials are among the analysed ones
  size_t simulated_trials = 0;           ///< analysed trials of simulated subjects
  size_t simulated_trials_excluded = 0;  ///< simulated trials in the input left out (no include_simulated)
  /// Trials with a faulty playback among the selected subjects' (left out unless include_faulty_playback),
  /// per subject and condition, in subject then condition order.
  std::vector<FaultyPlaybackCount> faulty_playback;
  size_t faulty_playback_trials = 0;
};

/// Runs every analysis on the trials: the real subjects' only, unless options.include_simulated.
/// Throws InputError only when nothing can be analysed (no trials; only simulated trials and
/// include_simulated not set). An absent reference skips what compares against it
/// (gains, paired tests, benefits, GLMM contrasts) and says so in `skipped`.
Analysis runAnalysis(const TrialSet& trials, const AnalysisOptions& options);

/// The results as JSON text (the keys are documented in docs/analysis.md).
std::string resultsJson(const Analysis& analysis);

/// Writes the report folder (created if needed). Each file is written
/// atomically; results.json is written last and marks a complete report.
void writeReport(const Analysis& analysis, const std::filesystem::path& dir);

}  // namespace fala::analysis
