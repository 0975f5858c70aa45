// The whole analysis of a study and its report folder (CSV tables,
// results.json, plots, index.html). Every part that can run runs; what was
// skipped is listed in results.json ("skipped") with the reason.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fala/analysis/confusions.h"
#include "fala/analysis/design.h"
#include "fala/analysis/glmm.h"
#include "fala/analysis/psychometric.h"
#include "fala/analysis/significance.h"
#include "fala/analysis/tables.h"
#include "fala/analysis/trials.h"

namespace fala::analysis {

struct AnalysisOptions {
  std::string reference;          ///< reference condition; empty = the first in byte order
  std::string real_video = "AV";  ///< condition whose gain the talking heads' gains are shares of
  int bootstrap_resamples = 2000;
  uint64_t seed = 1;         ///< bootstrap seeds derive from it
  bool tables_only = false;  ///< only the descriptive tables (the benchmark's baseline)
  bool plots = true;         ///< PNG/SVG plots and index.html
  bool glmm = true;          ///< fit the GLMMs (the slowest part)
};

struct Analysis {
  std::string source;
  AnalysisOptions options;
  Design design;
  Tables tables;
  PairedTests paired;
  std::optional<GlmmAnalysis> glmm;
  std::vector<PsychometricFit> psychometric;
  std::optional<ConfusionAnalysis> confusions;  ///< when every trial has a response
  std::vector<std::string> skipped;             ///< analyses or parts not run, with the reason
};

/// Runs every analysis on the trials. Throws InputError only when nothing can be
/// analysed (no trials, an absent reference).
Analysis runAnalysis(const TrialSet& trials, const AnalysisOptions& options);

/// The results as JSON text (the keys are documented in docs/analysis.md).
std::string resultsJson(const Analysis& analysis);

/// Writes the report folder (created if needed). Each file is written
/// atomically; results.json is written last and marks a complete report.
void writeReport(const Analysis& analysis, const std::filesystem::path& dir);

}  // namespace fala::analysis
