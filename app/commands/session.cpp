// `fala session …`: run a subject (the voting window), simulate subjects,
// export the answers.
#include <cstdio>

#include "commands/progress.h"
#include "commands/registry.h"
#include "fala/core/files.h"
#include "fala/experiment/simulate.h"
#include "fala/experiment/store.h"
#include "fala/experiment/study_loader.h"

namespace fala::cli {
namespace {
namespace fs = std::filesystem;

std::string defaultDb(const std::string& dir, const std::string& db) {
  return db.empty() ? (fs::path(dir) / "study.db").string() : db;
}

struct SimulateOptions {
  std::string dir, db;
  int subjects = 8;
  uint64_t seed = 1;
  std::string prefix = "SIM";
};

void runSimulate(const SimulateOptions& o) {
  const experiment::StimulusSetInfo set = experiment::openStimulusSet(o.dir);
  const std::string dbPath = defaultDb(o.dir, o.db);
  experiment::Store store(dbPath);
  experiment::SimulationOptions sim;
  sim.subjects = o.subjects;
  sim.seed = o.seed;
  sim.codePrefix = o.prefix;
  ProgressBar bar("simulate");
  const int perSubject = static_cast<int>(set.spec.stimuli.size());
  sim.progress = [&](int s, int done, int) { bar.update(static_cast<int64_t>(s) * perSubject + done, int64_t{o.subjects} * perSubject); };
  const auto summary = experiment::simulateSubjects(set, store, sim);
  bar.finish();
  std::printf("simulated %d subject(s) of study '%s': %d new answer(s), %.1f %% correct, in %s\n", summary.subjects,
              set.protocol.study.id.c_str(), summary.answered,
              summary.answered ? 100.0 * summary.correct / summary.answered : 0.0, dbPath.c_str());
}

struct ExportOptions {
  std::string db, out = "-";
};

void runExport(const ExportOptions& o) {
  if (!fs::is_regular_file(o.db)) throw InputError({o.db}, "no such study database");
  experiment::Store store(o.db);
  const std::string csv = experiment::trialsCsv(store.trials());
  if (o.out == "-") std::fwrite(csv.data(), 1, csv.size(), stdout);
  else writeFileAtomic(o.out, csv);
}

void setup(CLI::App& app) {
  CLI::App* session = app.add_subcommand("session", "Run, simulate and export listening sessions");
  session->require_subcommand(1);

  auto sim = std::make_shared<SimulateOptions>();
  CLI::App* s = session->add_subcommand(
      "simulate", "Simulated subjects (docs/simulated-subjects.md) through the same schedule and store as real ones");
  s->add_option("stimulus-dir", sim->dir, "A built stimulus set (fala stimuli build)")->required()->check(CLI::ExistingDirectory);
  s->add_option("--subjects", sim->subjects, "Number of simulated subjects")->capture_default_str()->check(CLI::Range(1, 10000));
  s->add_option("--db", sim->db, "Study database (default: <stimulus-dir>/study.db)");
  s->add_option("--seed", sim->seed, "Seed of the observers")->capture_default_str();
  s->add_option("--prefix", sim->prefix, "Subject code prefix")->capture_default_str();
  s->callback([sim] { runSimulate(*sim); });

  auto ex = std::make_shared<ExportOptions>();
  CLI::App* e = session->add_subcommand("export", "Write the tidy trial table (one row per answered trial) as CSV");
  e->add_option("db", ex->db, "Study database")->required();
  e->add_option("-o,--out", ex->out, "Output CSV ('-' for standard output)")->capture_default_str();
  e->callback([ex] { runExport(*ex); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
