// Playback figures of the voting window (issue 5, "Figures"): a whole
// 405-trial schedule (27 items × 5 SNRs × 3 conditions, as §VI) played in the
// real window with auto-answers, under Xvfb with OpenAL Soft's null device:
//   xvfb-run -a -s "-screen 0 1280x800x24" env ALSOFT_DRIVERS=null build/bench/playback_bench [clip_s]
// Prints mean and worst |frame presentation − k/fps| (goals: mean ≤ 1 ms,
// worst ≤ one frame), late and dropped frames (goal 0), answer-to-disk
// latency p50/p99 (goal p99 ≤ 50 ms), and same-run baselines: the frame period
// (the display's own interval here: Xvfb has no vblank, so frames are paced by
// the audio clock alone), how late the thread's sleeps wake, and the draw+swap time.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include "fala/experiment/store.h"
#include "fala/experiment/study_loader.h"
#include "fala/experiment/voting_window.h"

#include "../tests/experiment/gui/synthetic_set.h"  // the same synthetic set as the GUI test

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = static_cast<size_t>(std::min<double>(v.size() - 1, std::ceil(p * v.size()) - 1));
  return v[i];
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace fala;
  const double clip_s = argc > 1 ? std::atof(argv[1]) : 1.5;
  if (!std::getenv("DISPLAY")) {
    std::fprintf(stderr, "playback_bench: no DISPLAY; run under xvfb-run -a -s \"-screen 0 1280x800x24\"\n");
    return 2;
  }
  setenv("ALSOFT_DRIVERS", "null", 0);
  const fs::path dir = fs::temp_directory_path() / ("fala-playback-bench-" + std::to_string(::getpid()));
  fs::remove_all(dir);

  // 27 logatomes of §VI (C = p t k f s ʃ l ʎ ʒ; V1 = i a u); the ids only need
  // to be distinct and accepted by the protocol loader.
  test::SyntheticSetOptions o;
  o.items.clear();
  o.labels.clear();
  const char* consonants[] = {"p", "t", "k", "f", "s", "x", "l", "lh", "j"};
  const char* vowels[] = {"i", "a", "u"};
  for (const char* c : consonants)
    for (const char* v : vowels) {
      std::string id = std::string(c) + v + c + v;
      o.items.push_back(id);
      std::string label = id;
      for (char& ch : label) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      o.labels.push_back(label);
    }
  o.snrs_db = {0, -6, -12, -18, -24};  // §VI
  o.clip_s = clip_s;
  o.width = 320;
  o.height = 240;
  o.sessionToml = "inter_trial_interval_s = 0.05\n";
  // Three conditions as in §VI; the real-video condition needs recordings, so
  // a second talking-head condition stands in for it (the clips are synthetic
  // colour frames anyway: the figures measure playback, not the face).
  o.conditions = {{"audio", "kind = \"audio-only\""},
                  {"head", "kind = \"talking-head\"\nmodel = \"cdv\""},
                  {"head-civ", "kind = \"talking-head\"\nmodel = \"civ\""}};
  std::printf("writing 27 x 5 x 3 clips of %.2f s ...\n", clip_s);
  const auto t0 = std::chrono::steady_clock::now();
  test::writeSyntheticSet(dir, o);
  std::printf("  %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

  const experiment::StimulusSetInfo set = experiment::openStimulusSet(dir);
  experiment::Store store(dir / "study.db");
  experiment::VotingWindowOptions w;
  w.autoAnswer = true;
  std::vector<double> offsets, maxima, commits, drawSwap, overshoot;
  int late = 0, dropped = 0, shown = 0, trials = 0;
  {
    const experiment::VotingRunSummary s = experiment::runVotingWindow(set, store, "BENCH01", w);
    for (const auto& r : s.reports) {
      ++trials;
      offsets.push_back(r.avOffsetMean_ms);
      maxima.push_back(r.avOffsetMax_ms);
      late += r.lateFrames;
      dropped += r.droppedFrames;
      shown += r.shownFrames;
    }
    commits.insert(commits.end(), s.commit_ms.begin(), s.commit_ms.end());
    drawSwap.insert(drawSwap.end(), s.drawSwap_ms.begin(), s.drawSwap_ms.end());
    overshoot.insert(overshoot.end(), s.sleepOvershoot_ms.begin(), s.sleepOvershoot_ms.end());
  }
  // Mean over frames: each trial's mean weighted by its frame count is the
  // same here (equal clips), so the mean of trial means is the frame mean.
  const double period_ms = 1000.0 / 30.0;
  const double worst = *std::max_element(maxima.begin(), maxima.end());
  std::printf("\nplayback of %d trials (%d frames shown), clips %.2f s at 30 fps, %s\n", trials, shown,
              clip_s, "Xvfb + OpenAL null device");
  std::printf("  |presentation - k/fps| mean   %8.3f ms   (goal <= 1 ms)     ratio to frame period %.4f\n",
              mean(offsets), mean(offsets) / period_ms);
  std::printf("  |presentation - k/fps| worst  %8.3f ms   (goal <= %.1f ms)  ratio to frame period %.4f\n",
              worst, period_ms, worst / period_ms);
  std::printf("  late frames (> 1 period)      %8d\n", late);
  std::printf("  dropped frames                %8d      (goal 0)\n", dropped);
  std::printf(
      "  answer-to-disk latency        p50 %.3f ms  p99 %.3f ms  max %.3f ms  (goal p99 <= 50 ms), n = %zu\n",
      percentile(commits, 0.5), percentile(commits, 0.99), percentile(commits, 1.0), commits.size());
  std::printf("baselines measured in the same run:\n");
  std::printf("  frame period                  %8.3f ms\n", period_ms);
  std::printf("  draw + swap per frame         mean %.3f ms  p99 %.3f ms\n", mean(drawSwap),
              percentile(drawSwap, 0.99));
  std::printf("  sleep wake-up lateness        mean %.3f ms  p99 %.3f ms  (the OS's own timer jitter)\n",
              mean(overshoot), percentile(overshoot, 0.99));
  fs::remove_all(dir);
  return 0;
}
