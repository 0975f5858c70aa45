// Figure of issue 4: building protocols/demo.toml (27 items × 5 SNRs × 3
// conditions = 405 files) with `fala stimuli build --jobs 2`, against the
// same-run baseline of verifying that set (`fala stimuli verify`, which decodes
// every file once). Goal: build ≤ 120 s on the project's 2-core machine.
//
// Usage (from the source root): stimuli_bench [protocol] [jobs]; the protocol
// defaults to protocols/demo.toml. The `fala` binary is found beside
// this one (../app/fala in the build folder) or through $FALA_BINARY.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path falaBinary(const char* argv0) {
  if (const char* env = std::getenv("FALA_BINARY")) return env;
  return fs::absolute(fs::path(argv0)).parent_path().parent_path() / "app" / "fala";
}

// Runs the command (no shell), returns (exit code, wall seconds).
std::pair<int, double> timed(const std::vector<std::string>& args) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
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

}  // namespace

int main(int argc, char** argv) {
  const fs::path fala = falaBinary(argv[0]);
  const std::string protocol = argc > 1 ? argv[1] : std::string("protocols/demo.toml");
  const std::string jobs = argc > 2 ? argv[2] : "2";
  const fs::path out = fs::temp_directory_path() / ("fala-stimuli-bench-" + std::to_string(::getpid()));
  fs::remove_all(out);

  const auto [buildRc, build_s] =
      timed({fala.string(), "stimuli", "build", protocol, "-o", out.string(), "--jobs", jobs});
  if (buildRc != 0) {
    std::fprintf(stderr, "stimuli_bench: build failed (exit %d)\n", buildRc);
    return 1;
  }
  const size_t files = clipCount(out);
  const auto [verifyRc, verify_s] = timed({fala.string(), "stimuli", "verify", out.string()});
  const auto [resumeRc, resume_s] =
      timed({fala.string(), "stimuli", "build", protocol, "-o", out.string(), "--jobs", jobs});
  std::printf("stimuli_bench: %s, %zu clips, --jobs %s\n", protocol.c_str(), files, jobs.c_str());
  std::printf("  build                 %8.1f s  (%.3f s/file)  goal <= 120 s: %s\n", build_s, build_s / files,
              build_s <= 120 ? "met" : "NOT met");
  std::printf("  verify (baseline)     %8.1f s  exit %d   build/verify = %.1f\n", verify_s, verifyRc,
              build_s / verify_s);
  std::printf("  rebuild, all present  %8.1f s  exit %d   (resume: journal check only)\n", resume_s,
              resumeRc);
  fs::remove_all(out);
  return verifyRc == 0 && resumeRc == 0 ? 0 : 1;
}
