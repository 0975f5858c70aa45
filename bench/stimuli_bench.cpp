// Figure of issue 4: building protocols/demo.toml (27 items × 5 SNRs × 3
// conditions = 405 files) with `fala stimuli build --jobs 2`, against the
// same-run baseline of verifying that set (`fala stimuli verify`, which decodes
// every file once). Goal: build ≤ 120 s on the project's 2-core machine.
// Also printed: where the build's time goes (the build's own per-stage
// thread-seconds, from its standard error) and the load average, since other
// work on the machine skews every figure.
//
// Usage (from the source root): stimuli_bench [protocol] [jobs]; the protocol
// defaults to protocols/demo.toml. The `fala` binary is found beside
// this one (../app/fala in the build folder) or through $FALA_BINARY.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path falaBinary(const char* argv0) {
  if (const char* env = std::getenv("FALA_BINARY")) return env;
  return fs::absolute(fs::path(argv0)).parent_path().parent_path() / "app" / "fala";
}

// Runs the command (no shell), its standard error into `errFile` when given;
// returns (exit code, wall seconds).
std::pair<int, double> timed(const std::vector<std::string>& args, const fs::path& errFile = {}) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!errFile.empty()) {
      const int fd = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) ::dup2(fd, 2);
    }
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s};
}

size_t clipCount(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".mkv";
  return n;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  double one = 0, five = 0, fifteen = 0;
  in >> one >> five >> fifteen;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", one, five, fifteen);
  return buf;
}

// The build's own account (app/commands/stimuli.cpp printStages): a line
// "  time: W s wall, C s CPU (…)" followed by "    <stage> <seconds> …".
struct Breakdown {
  double wall_s = 0, cpu_s = 0;
  std::vector<std::pair<std::string, double>> stages;
  std::map<std::string, double> made;  ///< frames_rendered, frames_encoded, frames_reused, clips, clip_bytes
  double stage(const std::string& name) const {
    for (const auto& [n, s] : stages)
      if (n == name) return s;
    return 0;
  }
};

Breakdown readBreakdown(const fs::path& errFile) {
  Breakdown b;
  std::ifstream in(errFile);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  time: ", 0) != 0) continue;
    std::sscanf(line.c_str(), "  time: %lf s wall, %lf s CPU", &b.wall_s, &b.cpu_s);
    std::string stages;
    std::getline(in, stages);
    std::istringstream s(stages);
    std::string name;
    double seconds = 0;
    while (s >> name >> seconds) b.stages.emplace_back(name, seconds);
    std::string made;
    std::getline(in, made);
    std::istringstream m(made);
    m >> name;  // "made:"
    while (m >> name >> seconds) b.made[name] = seconds;
  }
  return b;
}

void printBreakdown(const Breakdown& b, int jobs) {
  if (b.stages.empty()) {
    std::printf("  (the build printed no time breakdown)\n");
    return;
  }
  double total = 0;
  for (const auto& [name, s] : b.stages) total += s;
  std::printf("  where the build's time goes (thread-seconds, summed over %d workers + the main thread):\n",
              jobs);
  for (const auto& [name, s] : b.stages)
    std::printf("    %-10s %7.1f s  %5.1f %%\n", name.c_str(), s, total > 0 ? 100 * s / total : 0.0);
  std::printf("    %-10s %7.1f s  (process CPU %.1f s over %.1f s wall: %.2f of 2 cores)\n", "total", total,
              b.cpu_s, b.wall_s, b.wall_s > 0 ? b.cpu_s / b.wall_s : 0.0);
  auto made = [&b](const char* name) {
    const auto it = b.made.find(name);
    return it == b.made.end() ? 0.0 : it->second;
  };
  const double rendered = made("frames_rendered"), encoded = made("frames_encoded"), clips = made("clips");
  std::printf("  frames: %.0f rendered (%.1f ms each), %.0f encoded (%.1f ms each), %.0f reused as packets\n",
              rendered, rendered > 0 ? 1000 * b.stage("rendering") / rendered : 0.0, encoded,
              encoded > 0 ? 1000 * b.stage("encoding") / encoded : 0.0, made("frames_reused"));
  std::printf("  clips: %.0f muxed (%.1f ms each), %.0f MB in all\n", clips,
              clips > 0 ? 1000 * b.stage("muxing") / clips : 0.0, made("clip_bytes") / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path fala = falaBinary(argv[0]);
  const std::string protocol = argc > 1 ? argv[1] : std::string("protocols/demo.toml");
  const std::string jobs = argc > 2 ? argv[2] : "2";
  const fs::path out = fs::temp_directory_path() / ("fala-stimuli-bench-" + std::to_string(::getpid()));
  const fs::path errFile = out.string() + ".stderr";
  fs::remove_all(out);

  const std::string loadBefore = loadAverage();
  const auto [buildRc, build_s] =
      timed({fala.string(), "stimuli", "build", protocol, "-o", out.string(), "--jobs", jobs}, errFile);
  const std::string loadAfterBuild = loadAverage();
  if (buildRc != 0) {
    std::fprintf(stderr, "stimuli_bench: build failed (exit %d), its messages in %s\n", buildRc,
                 errFile.c_str());
    return 1;
  }
  const Breakdown breakdown = readBreakdown(errFile);
  const size_t files = clipCount(out);
  const auto [verifyRc, verify_s] = timed({fala.string(), "stimuli", "verify", out.string()});
  const auto [resumeRc, resume_s] =
      timed({fala.string(), "stimuli", "build", protocol, "-o", out.string(), "--jobs", jobs}, errFile);
  std::printf("stimuli_bench: %s, %zu clips, --jobs %s\n", protocol.c_str(), files, jobs.c_str());
  std::printf("  load average (1, 5, 15 min): %s before the build, %s after it\n", loadBefore.c_str(),
              loadAfterBuild.c_str());
  std::printf("  build                 %8.1f s  (%.3f s/file)  goal <= 120 s: %s\n", build_s, build_s / files,
              build_s <= 120 ? "met" : "NOT met");
  std::printf("  verify (baseline)     %8.1f s  exit %d   build/verify = %.1f\n", verify_s, verifyRc,
              build_s / verify_s);
  std::printf("  rebuild, all present  %8.1f s  exit %d   (resume: journal check only)\n", resume_s,
              resumeRc);
  printBreakdown(breakdown, std::atoi(jobs.c_str()));
  fs::remove_all(out);
  fs::remove(errFile);
  return verifyRc == 0 && resumeRc == 0 ? 0 : 1;
}
