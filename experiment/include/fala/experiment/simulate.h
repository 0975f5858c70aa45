// Running simulated subjects through real sessions (same schedule and store
// code as the voting window): docs/simulated-subjects.md.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "fala/experiment/observer_model.h"
#include "fala/experiment/study_loader.h"

namespace fala::experiment {

struct SimulationOptions {
  int subjects = 8;
  uint64_t seed = 1;
  std::string codePrefix = "SIM";  ///< subject codes SIM001, SIM002, …
  ObserverParams observer;
  /// Called after each answer (subject index, trials done, trials total).
  std::function<void(int, int, int)> progress;
};

struct SimulationSummary {
  int subjects = 0;
  int answered = 0;  ///< answers committed by this run (resumed subjects count only new ones)
  int correct = 0;
};

/// The viseme class of each item, from its first consonant (the context-
/// independent model's viseme for it): what a lip-reader can tell apart.
std::vector<ItemInfo> itemClasses(const stimuli::Protocol& protocol);

/// The code of simulated subject `index` (0-based): prefix + 1-based number, 3 digits at least.
std::string simulatedSubjectCode(const std::string& prefix, int index);

/// InputError naming --prefix (or --subjects) when the codes the options make
/// are not valid subject codes (Store::subject): call before opening a database.
void checkSimulationOptions(const SimulationOptions& options);

/// Runs (or resumes) each simulated subject to the end of its schedule.
SimulationSummary simulateSubjects(const StimulusSetInfo& set, Store& store,
                                   const SimulationOptions& options);

}  // namespace fala::experiment
