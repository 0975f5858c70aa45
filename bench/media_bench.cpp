// Clip encoding speed (issue 3, "Figures"): a 10-s 640×480 30-fps clip of
// synthetic frames + 48 kHz stereo 24-bit audio, encoded with ClipWriter
// (FFV1 + PCM, Matroska), as × real time; decoding the same clip with
// ClipReader (every frame to RGBA, all audio) is the same-run baseline.
// Only the library calls are timed, not the making of the synthetic frames.
// Usage: media_bench [output-folder]   (default: the system temp folder)
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "fala/media/audio.h"
#include "fala/media/clip.h"
#include "fala/media/clip_reader.h"

namespace {
namespace fs = std::filesystem;
using namespace fala::media;
using Clock = std::chrono::steady_clock;

constexpr int kWidth = 640, kHeight = 480;
constexpr double kSeconds = 10.0;

/// A smooth frame like a rendered face: a vertical gradient and a shaded
/// ellipse whose height changes with k (a mouth-like motion).
void drawFrame(int64_t k, std::vector<uint8_t>& rgba) {
  const double open = 0.5 + 0.5 * std::sin(static_cast<double>(k) * 0.3);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      uint8_t* p = &rgba[(static_cast<size_t>(y) * kWidth + x) * 4];
      const double dx = (x - 320.0) / 180.0, dy = (y - 240.0) / (200.0 * (0.8 + 0.2 * open));
      const double r2 = dx * dx + dy * dy;
      if (r2 < 1.0) {
        const double shade = 0.6 + 0.4 * std::sqrt(1.0 - r2);
        p[0] = static_cast<uint8_t>(220 * shade), p[1] = static_cast<uint8_t>(170 * shade);
        p[2] = static_cast<uint8_t>(140 * shade);
      } else {
        p[0] = static_cast<uint8_t>(40 + y / 8), p[1] = static_cast<uint8_t>(50 + y / 6), p[2] = 90;
      }
      p[3] = 255;
    }
  }
}

AudioBuffer speechLikeAudio() {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.1);
  const int rate = 48000;
  std::vector<double> v(static_cast<size_t>(kSeconds * rate) * 2);
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = std::clamp(n(rng) * std::sin(static_cast<double>(i) * 1e-4), -1.0, 1.0);
  return fromDouble(v, rate, 2, SampleEncoding::Pcm24);
}

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

/// CPU seconds used by this process so far (all threads): a figure that holds
/// up when other jobs share the machine, unlike wall time.
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

double drawingCpu_s = 0.0;  // CPU spent drawing synthetic frames, subtracted from the encode figure

double encode(const fs::path& path, const AudioBuffer& audio, int threads, int slices) {
  std::vector<uint8_t> frame(static_cast<size_t>(kWidth) * kHeight * 4);
  Clock::duration timed{};
  auto t0 = Clock::now();
  ClipWriter writer(path, {kWidth, kHeight, {30, 1}, threads, slices}, audio);
  timed += Clock::now() - t0;
  for (int64_t k = 0; k < writer.framesExpected(); ++k) {
    const double c0 = cpuSeconds();
    drawFrame(k, frame);
    drawingCpu_s += cpuSeconds() - c0;
    t0 = Clock::now();
    writer.writeFrame(frame);
    timed += Clock::now() - t0;
  }
  t0 = Clock::now();
  writer.finish();
  timed += Clock::now() - t0;
  return seconds(timed);
}

double decode(const fs::path& path, int64_t& frames) {
  const auto t0 = Clock::now();
  ClipReader reader(path);
  VideoFrame f;
  frames = 0;
  while (reader.nextFrame(f)) ++frames;
  const AudioBuffer audio = reader.readAudio();
  if (audio.frames() <= 0) std::fprintf(stderr, "no audio decoded\n");
  return seconds(Clock::now() - t0);
}

std::string loadAverage() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  char buf[128] = "unknown\n";
  if (f) {
    if (!std::fgets(buf, sizeof buf, f)) std::snprintf(buf, sizeof buf, "unknown\n");
    std::fclose(f);
  }
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path();
  const fs::path clip = dir / "fala-media-bench.mkv";
  const AudioBuffer audio = speechLikeAudio();
  std::printf("clip: %.0f s, %dx%d, 30 fps, FFV1 (bgr0) + pcm_s24le 48 kHz stereo, Matroska\n", kSeconds,
              kWidth, kHeight);
  struct Setting {
    int threads, slices;
  };
  for (const Setting s : {Setting{2, 4}, Setting{1, 4}, Setting{2, 12}}) {
    drawingCpu_s = 0.0;
    const double cpu0 = cpuSeconds();
    const double enc = encode(clip, audio, s.threads, s.slices);
    const double cpu1 = cpuSeconds() - drawingCpu_s;
    int64_t frames = 0;
    const double dec = decode(clip, frames);
    const double cpu2 = cpuSeconds();
    std::printf(
        "threads %d, slices %2d: encode %6.3f s = %5.2fx real time; decode (baseline) %6.3f s = %5.2fx real "
        "time; "
        "encode/decode time ratio %.2f; %lld frames, %.1f MB\n",
        s.threads, s.slices, enc, kSeconds / enc, dec, kSeconds / dec, enc / dec,
        static_cast<long long>(frames), static_cast<double>(fs::file_size(clip)) / 1e6);
    // The encode CPU time includes drawing the synthetic frames.
    std::printf(
        "    CPU time: encode %.3f s (frame drawing excluded), decode %.3f s; clip seconds per CPU second: "
        "encode %.2f, decode %.2f\n",
        cpu1 - cpu0, cpu2 - cpu1, kSeconds / (cpu1 - cpu0), kSeconds / (cpu2 - cpu1));
  }
  fs::remove(clip);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("load average at the end: %s", loadAverage().c_str());
  std::printf("peak resident memory: %.1f MB\n", static_cast<double>(usage.ru_maxrss) / 1024.0);
  return 0;
}
