// Playback figures of the voting window (issue 5, "Figures"): a whole
// 405-trial schedule (27 items × 5 SNRs × 3 conditions, as §VI) played in the
// real window with auto-answers, under Xvfb with OpenAL Soft's null device:
//   xvfb-run -a -s "-screen 0 1280x800x24" env ALSOFT_DRIVERS=null build/bench/playback_bench
//       [--trials N] [--clip S] [--trace] [--realtime]
// --trials stops after N answers (default: the whole 405-trial schedule, the
// issue's figure); --clip sets the clip length (default 1.5 s); --trace prints
// every frame that was late, dropped or off by more than 2 ms; --realtime
// plays at real-time priority (VotingWindowOptions::realtime).
// Prints mean and worst |frame presentation − k/fps| (goals: mean ≤ 1 ms,
// worst ≤ one frame), late and dropped frames (goal 0), answer-to-disk
// latency p50/p99 (goal p99 ≤ 50 ms), and same-run baselines: the frame period
// (the display's own interval here: Xvfb has no vblank, so frames are paced by
// the audio clock alone), how late the thread's sleeps wake, and the draw+swap time.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "fala/experiment/store.h"
#include "fala/experiment/study_loader.h"
#include "fala/experiment/voting_window.h"

#include "../tests/experiment/gui/synthetic_set.h"  // the same synthetic set as the GUI test

namespace {

/// Passes every screen and answers the right item as soon as the panel
/// opens; after `stopAfter` test answers (0: never) it closes the window,
/// as an abort.
class RightAnswers : public fala::experiment::AnswerDriver {
 public:
  explicit RightAnswers(int stopAfter) : stopAfter_(stopAfter) {}
  void tick(fala::experiment::TrialFlow& flow) override {
    using fala::experiment::Screen;
    const Screen s = flow.screen();
    if (s == Screen::Instructions || s == Screen::PracticeDone || s == Screen::Break || s == Screen::End) {
      flow.proceed();
    } else if (s == Screen::Answering) {
      flow.answer(flow.currentStimulus().item);
      if (stopAfter_ > 0 && static_cast<int>(flow.commitLatencies_ms().size()) >= stopAfter_)
        flow.windowClosed();
    }
  }

 private:
  int stopAfter_;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = static_cast<size_t>(std::min<double>(v.size() - 1, std::ceil(p * v.size()) - 1));
  return v[i];
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// The machine's own stalls, measured beside the playback: a thread that
/// sleeps 1 ms at a time and records every wake-up more than 5 ms late. On a
/// virtual machine whose CPUs the host takes away (steal time), this thread
/// stalls as the window does; it competes with nothing of the playback.
class StallProbe {
 public:
  struct Stall {
    double end_ms, length_ms;
  };
  StallProbe() : thread_([this] { run(); }) {}
  ~StallProbe() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  const std::vector<Stall>& stalls() const { return stalls_; }
  int64_t wakeups() const { return wakeups_; }

 private:
  static double nowMs() {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  void run() {
    while (!stop_) {
      const double t0 = nowMs();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const double t1 = nowMs();
      ++wakeups_;
      if (t1 - t0 - 1.0 > 5.0) stalls_.push_back({t1, t1 - t0 - 1.0});
    }
  }
  std::atomic<bool> stop_{false};
  std::vector<Stall> stalls_;
  int64_t wakeups_ = 0;
  std::thread thread_;
};

/// CPU time the hypervisor gave to others (/proc/stat "steal"), seconds.
double stealSeconds() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (!f) return 0;
  unsigned long long v[8] = {};
  const int n = std::fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3],
                            &v[4], &v[5], &v[6], &v[7]);
  std::fclose(f);
  return n == 8 ? static_cast<double>(v[7]) / static_cast<double>(sysconf(_SC_CLK_TCK)) : 0;
}

/// Where the frames that missed their time went wrong (docs/session-gui.md "Figures").
void diagnose(const fala::experiment::VotingRunSummary& s, const std::vector<StallProbe::Stall>& stalls,
              bool trace) {
  using fala::experiment::FrameTiming;
  std::vector<double> prepare, draw, swap, wait, wakeLate, frame0, others, loads = s.load_ms;
  for (const FrameTiming& f : s.frames) {
    prepare.push_back(f.prepare_ms);
    draw.push_back(f.draw_ms);
    swap.push_back(f.swap_ms);
    wait.push_back(f.wait_ms);
    wakeLate.push_back(f.wakeLate_ms);
    (f.k == 0 ? frame0 : others).push_back(std::abs(f.shown_s - f.due_s) * 1000.0);
  }
  auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("  %-30s p50 %8.3f  p99 %8.3f  max %8.3f  mean %8.3f ms\n", name, percentile(v, 0.5),
                percentile(v, 0.99), percentile(v, 1.0), mean(v));
  };
  std::printf("\nper-frame phases (%zu frames shown, %d of them redrawing the clip area only):\n",
              s.frames.size(), s.partialFrames);
  row("|offset| frame 0", frame0);
  row("|offset| frames 1..", others);
  row("fetch + upload", prepare);
  row("draw (ImGui + glFinish)", draw);
  row("wait for the audio clock", wait);
  row("clock at swap start - target", wakeLate);
  row("swap", swap);
  row("clip load (in the interval)", loads);
  // A frame off by more than 2 ms or preceded by drops: blame the phase that overran.
  const double swap50 = percentile(swap, 0.5);
  int bad = 0, byMachine = 0, byCatchUp = 0, byJump = 0, byLateDraw = 0, byLateWake = 0, byNotReady = 0,
      bySwap = 0, other = 0;
  int badFrame0 = 0, skipped = 0, prevPlay = -1;
  bool prevBad = false;
  for (const FrameTiming& f : s.frames) {
    const double off_ms = (f.shown_s - f.due_s) * 1000.0;
    const bool isBad = std::abs(off_ms) > 2.0 || f.skipped > 0;
    const bool prevWasBad = prevBad;
    prevBad = isBad;
    const int prevPlayWas = prevPlay;
    prevPlay = f.play;
    if (!isBad) continue;
    ++bad;
    skipped += f.skipped;
    if (f.k == 0) ++badFrame0;
    const char* why = "other";
    // The step's span: from its start (after the previous swap) to its swap's return.
    const double begin_ms = f.at_ms - f.prepare_ms - f.draw_ms - f.wait_ms - f.swap_ms - 1.0;
    bool machine = false;
    for (const StallProbe::Stall& st : stalls)
      machine = machine || (st.end_ms > begin_ms && st.end_ms - st.length_ms < f.at_ms && st.length_ms > 5.0);
    const bool afterLate = prevWasBad && prevPlayWas == f.play;
    if (machine)
      why = "machine stalled", ++byMachine;
    else if (afterLate && f.wait_ms < 0.05)
      why = "catching up after the previous frame", ++byCatchUp;
    else if (f.notReady > 0)
      why = "decoder behind", ++byNotReady;
    else if (f.clockJump_ms > 1.0)
      why = "audio clock step", ++byJump;
    else if (f.wakeLate_ms > 1.0 && f.wait_ms < 0.05)
      why = "drawn too late", ++byLateDraw;
    else if (f.wakeLate_ms > 1.0)
      why = "woke late", ++byLateWake;
    else if (f.swap_ms > swap50 + 1.0)
      why = "swap slow", ++bySwap;
    else
      ++other;
    if (trace)
      std::printf(
          "  play %3d k %2lld  off %+8.3f ms  skipped %d  notReady %d  prep %6.2f  draw %6.2f  wait %6.2f  "
          "wakeLate %6.2f  swap %6.2f  clockJump %6.2f  -> %s\n",
          f.play, static_cast<long long>(f.k), off_ms, f.skipped, f.notReady, f.prepare_ms, f.draw_ms,
          f.wait_ms, f.wakeLate_ms, f.swap_ms, f.clockJump_ms, why);
  }
  std::printf(
      "frames off by > 2 ms or after a drop: %d (frame 0: %d; %d frames dropped before them)\n"
      "  causes: the machine stalled meanwhile (stall probe) %d, catching up after the previous frame %d; "
      "otherwise: decoder behind %d, audio clock step %d, drawn too late %d, woke late %d, swap slow %d, "
      "other "
      "%d\n",
      bad, badFrame0, skipped, byMachine, byCatchUp, byNotReady, byJump, byLateDraw, byLateWake, bySwap,
      other);
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace fala;
  double clip_s = 1.5;
  int maxTrials = 0;
  bool trace = false;
  bool realtime = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--trials" && i + 1 < argc)
      maxTrials = std::atoi(argv[++i]);
    else if (a == "--clip" && i + 1 < argc)
      clip_s = std::atof(argv[++i]);
    else if (a == "--trace")
      trace = true;
    else if (a == "--realtime")
      realtime = true;
    else if (!a.empty() && (std::isdigit(static_cast<unsigned char>(a[0])) || a[0] == '.'))
      clip_s = std::atof(a.c_str());  // the former positional clip length
    else {
      std::fprintf(stderr, "usage: playback_bench [--trials N] [--clip S] [--trace] [--realtime]\n");
      return 2;
    }
  }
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
  w.answerDriver = std::make_shared<RightAnswers>(maxTrials);
  w.realtime = realtime;
  std::vector<double> offsets, maxima, commits, drawSwap, overshoot;
  int late = 0, dropped = 0, shown = 0, trials = 0;
  double offsetSum_ms = 0;
  double loadAvg[3] = {0, 0, 0};
  getloadavg(loadAvg, 3);
  const auto runStart = std::chrono::steady_clock::now();
  const double steal0 = stealSeconds();
  {
    StallProbe probe;
    const experiment::VotingRunSummary s = experiment::runVotingWindow(set, store, "BENCH01", w);
    probe.stop();
    const double steal_s = stealSeconds() - steal0;
    const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - runStart).count();
    double loadAfter[3] = {0, 0, 0};
    getloadavg(loadAfter, 3);
    std::printf("played in %.1f s; load average before %.2f %.2f %.2f, after %.2f %.2f %.2f\n", run_s,
                loadAvg[0], loadAvg[1], loadAvg[2], loadAfter[0], loadAfter[1], loadAfter[2]);
    if (realtime)
      std::printf("real-time priority while clips play: %s\n", s.realtime ? "granted" : "refused");
    std::vector<double> stallLengths;
    for (const auto& st : probe.stalls()) stallLengths.push_back(st.length_ms);
    std::printf(
        "machine stalls (a 1-ms sleep loop beside the playback waking > 5 ms late): %zu in %lld wake-ups, "
        "max %.1f ms, %zu over one frame; steal time %.2f s (of %.1f s x 2 CPUs)\n",
        stallLengths.size(), static_cast<long long>(probe.wakeups()), percentile(stallLengths, 1.0),
        static_cast<size_t>(std::count_if(stallLengths.begin(), stallLengths.end(),
                                          [](double v) { return v > 1000.0 / 30.0; })),
        steal_s, run_s);
    diagnose(s, probe.stalls(), trace);
    for (const auto& r : s.reports) {
      ++trials;
      offsets.push_back(r.avOffsetMean_ms);
      offsetSum_ms += r.avOffsetMean_ms * r.shownFrames;
      maxima.push_back(r.avOffsetMax_ms);
      late += r.lateFrames;
      dropped += r.droppedFrames;
      shown += r.shownFrames;
    }
    commits.insert(commits.end(), s.commit_ms.begin(), s.commit_ms.end());
    drawSwap.insert(drawSwap.end(), s.drawSwap_ms.begin(), s.drawSwap_ms.end());
    overshoot.insert(overshoot.end(), s.sleepOvershoot_ms.begin(), s.sleepOvershoot_ms.end());
  }
  // Figures from the playback logs as stored with the trials; the mean is over frames.
  const double period_ms = 1000.0 / 30.0;
  const double worst = maxima.empty() ? 0 : *std::max_element(maxima.begin(), maxima.end());
  const double meanOffset_ms = shown > 0 ? offsetSum_ms / shown : 0;
  std::printf("\nplayback of %d trials (%d frames shown), clips %.2f s at 30 fps, %s\n", trials, shown,
              clip_s, "Xvfb + OpenAL null device");
  std::printf("  |presentation - k/fps| mean   %8.3f ms   (goal <= 1 ms)     ratio to frame period %.4f\n",
              meanOffset_ms, meanOffset_ms / period_ms);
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
