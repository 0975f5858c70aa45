// Time to the first screen of `fala session run` on a built stimulus set
// (issue 16's figure "session run to the first screen ≤ 2 s"; docs/session-gui.md,
// "Start-up"), against a baseline measured in the same run: the start that
// hashes every file before the first trial (--full-check, what every start
// did before the start-up cache).
//
//   xvfb-run -a -s "-screen 0 1280x800x24" build/bench/startup_bench <stimulus-set> [--rounds N]
//
// The set is read, never written (the study databases live in a temporary folder).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "fala/core/error.h"
#include "fala/experiment/study_loader.h"
#include "fala/experiment/voting_window.h"

namespace {
namespace fs = std::filesystem;
using namespace fala;

double steadyMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Closes the window once the instructions have been on screen (the driver
/// is called before each frame is drawn: the second call at the instructions).
class CloseAtInstructions : public experiment::AnswerDriver {
 public:
  void tick(experiment::TrialFlow& flow) override {
    if (flow.screen() == experiment::Screen::Instructions && ++seen_ == 2) flow.windowClosed();
  }

 private:
  int seen_ = 0;
};

struct Start {
  double read_s = 0, firstScreen_s = 0, instructions_s = 0;
  size_t hashed = 0;
};

/// One start of a session as the command does it, from reading the set to the instructions.
Start start(const fs::path& set, const fs::path& db, bool fullCheck) {
  const double t0 = steadyMs();
  const experiment::StimulusSetInfo info = experiment::openStimulusSet(set, /*verifyFiles=*/false);
  const double read_s = (steadyMs() - t0) / 1000.0;
  experiment::VotingWindowOptions w;
  w.fullCheck = fullCheck;
  w.answerDriver = std::make_shared<CloseAtInstructions>();
  const experiment::VotingRunSummary s = experiment::runVotingWindow(info, db, "BENCH01", w);
  return {read_s, (s.firstScreen_ms - t0) / 1000.0, (s.instructions_ms - t0) / 1000.0, s.hashedAtStart};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: startup_bench <stimulus-set> [--rounds N]\n");
    return 2;
  }
  const fs::path set = argv[1];
  int rounds = 2;
  for (int i = 2; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--rounds") rounds = std::max(1, std::atoi(argv[++i]));
  if (!std::getenv("DISPLAY")) {
    std::fprintf(stderr, "startup_bench: no DISPLAY; run under xvfb-run -a -s \"-screen 0 1280x800x24\"\n");
    return 2;
  }
  setenv("ALSOFT_DRIVERS", "null", 0);
  const fs::path tmp = fs::temp_directory_path() / ("fala-startup-bench-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  try {
    std::vector<double> fresh, freshInstr, resumeFirst, resumeInstr, full;
    size_t files = 0;
    for (int r = 0; r < rounds; ++r) {
      const fs::path db = tmp / ("round" + std::to_string(r) + ".db");
      const Start a =
          start(set, db, false);  // first start: no record yet, every file hashed (window at once)
      const Start b = start(set, db, false);  // a later start (a resume): by size, mtime and inode
      const Start c = start(set, tmp / ("full" + std::to_string(r) + ".db"), true);  // the baseline
      files = a.hashed;
      fresh.push_back(a.firstScreen_s);
      freshInstr.push_back(a.instructions_s);
      resumeFirst.push_back(b.firstScreen_s);
      resumeInstr.push_back(b.instructions_s);
      full.push_back(c.instructions_s);
      std::printf(
          "round %d: first start: screen %.3f s, instructions %.2f s (%zu files hashed); later start: "
          "screen %.3f s, instructions %.3f s (%zu hashed); full check: instructions %.2f s\n",
          r + 1, a.firstScreen_s, a.instructions_s, a.hashed, b.firstScreen_s, b.instructions_s, b.hashed,
          c.instructions_s);
    }
    std::printf("\n%s: %zu stimulus files, medians of %d round(s)\n", set.string().c_str(), files, rounds);
    std::printf(
        "  before (every file hashed before the first screen, --full-check): %.2f s to the instructions\n",
        median(full));
    std::printf("  now, first start: progress screen after %.3f s, instructions after %.2f s\n",
                median(fresh), median(freshInstr));
    std::printf("  now, later starts: progress screen after %.3f s, instructions after %.3f s\n",
                median(resumeFirst), median(resumeInstr));
    std::printf("  ratio, time to the first screen, before / now (later start): %.1fx; first start: %.1fx\n",
                median(full) / std::max(1e-9, median(resumeFirst)),
                median(full) / std::max(1e-9, median(fresh)));
    std::printf("  ratio, time to the instructions, before / now (later start): %.1fx\n",
                median(full) / std::max(1e-9, median(resumeInstr)));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "startup_bench: %s\n", e.what());
    fs::remove_all(tmp);
    return 1;
  }
  fs::remove_all(tmp);
  return 0;
}
