// Trajectory synthesis speed (issue 2 figure): phones → visemes → eq. 1
// trajectories sampled at 30 fps, as × real time, against writing the same
// rows as CSV text measured in the same run (the baseline).
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "fala/motion/trajectory.h"
#include "fala/phonetics/phone.h"
#include "fala/visemes/viseme.h"

using namespace fala;
using Clock = std::chrono::steady_clock;

namespace {

// Ten minutes of 'CVCV logatomes separated by short pauses.
phonetics::Transcription syntheticUtterance(double duration_s, unsigned seed) {
  const char* consonants[] = {"p", "t", "k", "f", "s", "ʃ", "l", "ʎ", "ʁ", "m", "n", "b", "d", "g", "v", "z"};
  const char* stressed[] = {"i", "a", "u", "e", "o", "ɛ", "ɔ"};
  const char* unstressed[] = {"ɪ", "ɐ", "ʊ"};
  std::mt19937 rng(seed);
  auto pick = [&](auto& arr) { return std::string(arr[rng() % std::size(arr)]); };
  phonetics::Transcription t;
  double now = 0;
  auto add = [&](std::string ipa, double dur) {
    t.phones.push_back({std::move(ipa), now, now + dur});
    now += dur;
  };
  add(phonetics::kPause, 0.2);
  while (now < duration_s) {
    add(pick(consonants), 0.08);
    add(pick(stressed), 0.14);
    add(pick(consonants), 0.07);
    add(pick(unstressed), 0.10);
    add(phonetics::kPause, (rng() % 4 == 0) ? 0.5 : 0.12);
  }
  return t;
}

template <typename F>
double bestOf(int runs, F&& f) {
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main() {
  const double fps = 30.0;
  const double duration_s = 600.0;
  const phonetics::Transcription utterance = syntheticUtterance(duration_s, 1);
  const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
  const int64_t frames = motion::framesCovering(utterance.end_s(), fps);

  std::vector<visemes::Posture> postures;
  auto synthesis = [&](motion::Timing timing) {
    motion::TrajectoryOptions o;
    o.timing = timing;
    return bestOf(5, [&] {
      const auto track = visemes::assignVisemes(utterance, model);
      const auto traj = motion::FiducialTrajectory::build(track, o);
      postures = traj.sample(fps, frames);
    });
  };
  const double paper_s = synthesis(motion::Timing::Paper);
  const double synth_s = synthesis(motion::Timing::Physiological);  // the default: its rows are written below

  std::string text;
  const double write_s = bestOf(5, [&] {
    text.clear();
    char row[512];
    for (int64_t k = 0; k < frames; ++k) {
      const auto& p = postures[static_cast<size_t>(k)];
      const int n =
          std::snprintf(row, sizeof row, "%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                        motion::frameTime(k, fps), p.p[0].x, p.p[0].y, p.p[0].z, p.p[1].x, p.p[1].y, p.p[1].z,
                        p.p[2].x, p.p[2].y, p.p[2].z, p.p[3].x, p.p[3].y, p.p[3].z);
      text.append(row, static_cast<size_t>(n));
    }
  });

  const double audio_s = utterance.end_s();
  std::printf("trajectory_bench: %.0f s of speech (%zu phones), %lld frames at %.0f fps\n", audio_s,
              utterance.phones.size(), static_cast<long long>(frames), fps);
  std::printf("  synthesis, physiological timing (default): %8.3f ms  = %10.0f x real time\n", synth_s * 1e3,
              audio_s / synth_s);
  std::printf("  synthesis, paper timing (eq. 1 only):      %8.3f ms  = %10.0f x real time\n", paper_s * 1e3,
              audio_s / paper_s);
  std::printf("  baseline (writing the same CSV rows):      %8.3f ms  = %10.0f x real time\n", write_s * 1e3,
              audio_s / write_s);
  std::printf("  synthesis / baseline time ratio: %.3f   (goal: synthesis >= 10000 x real time: %s)\n",
              synth_s / write_s, audio_s / synth_s >= 10000 ? "met" : "NOT met");
  return 0;
}
