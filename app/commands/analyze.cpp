// `fala analyze <trials.csv> -o <report-dir> [--reference <condition>]`:
// the statistics of an intelligibility study (see docs/analysis.md).
#include <cstdio>
#include <memory>
#include <string>

#include "fala/analysis/report.h"
#include "fala/analysis/trials.h"

#include "commands/registry.h"

namespace fala::cli {
namespace {

struct AnalyzeOptions {
  std::string input;
  std::string outDir;
  analysis::AnalysisOptions analysis;
};

void runAnalyze(const AnalyzeOptions& o) {
  const analysis::TrialSet trials = analysis::readTrials(o.input);
  const analysis::Analysis result = analysis::runAnalysis(trials, o.analysis);
  analysis::writeReport(result, o.outDir);
  std::printf("fala analyze: %zu trials, %zu subjects, reference %s; report in %s\n", result.design.trials(),
              result.design.subjects.size(), result.design.conditions.front().c_str(), o.outDir.c_str());
  for (const auto& s : result.skipped) std::fprintf(stderr, "fala analyze: note: %s\n", s.c_str());
}

void setup(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd =
      app.add_subcommand("analyze", "Analyse an intelligibility study: tables, tests, GLMM, report");
  cmd->add_option("trials", o->input, "Trials CSV (subject,condition,snr_db,item,correct[,response,…])")
      ->required();
  cmd->add_option("-o,--out", o->outDir, "Report folder")->required();
  cmd->add_option("--reference", o->analysis.reference,
                  "Reference condition (default: the first condition in byte order)");
  cmd->add_option("--real-video", o->analysis.real_video, "Real-video condition for the share of its gain")
      ->capture_default_str();
  cmd->add_option("--bootstrap", o->analysis.bootstrap_resamples, "Bootstrap resamples")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--seed", o->analysis.seed, "Seed of the bootstrap and the simulations")
      ->capture_default_str();
  cmd->callback([o] { runAnalyze(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
