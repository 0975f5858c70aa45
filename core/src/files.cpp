#include "fala/core/files.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <openssl/evp.h>

#include "fala/core/error.h"

namespace fala {
namespace fs = std::filesystem;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const char* why = errno ? std::strerror(errno) : "cannot open";
    throw InputError({path.string()}, std::string("cannot read file: ") + why);
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError({path.string()}, "read error");
  return bytes;
}

static void fsyncPath(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

static fs::path tempSibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  fs::path t = target;
  t += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return t;
}

AtomicOutput::AtomicOutput(fs::path target) : target_(std::move(target)), temp_(tempSibling(target_)) {}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicOutput::commit(Sync sync) {
  if (!fs::exists(temp_))
    throw InternalError("AtomicOutput::commit: nothing was written to " + temp_.string());
  if (sync == Sync::Now) fsyncPath(temp_, false);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec)
    throw SystemError("cannot rename " + temp_.string() + " to " + target_.string() + ": " + ec.message());
  committed_ = true;
  if (sync == Sync::Deferred) return;
  const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  fsyncPath(dir, true);
}

void syncFilesystem(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) throw SystemError("cannot open " + dir.string() + " to sync it: " + std::strerror(errno));
  const int r = ::syncfs(fd);
  const int e = errno;
  ::close(fd);
  if (r != 0) throw SystemError("cannot sync the files under " + dir.string() + ": " + std::strerror(e));
}

void writeFileAtomic(const fs::path& path, std::string_view bytes, Sync sync) {
  AtomicOutput out(path);
  {
    std::ofstream f(out.tempPath(), std::ios::binary | std::ios::trunc);
    if (!f) throw SystemError("cannot create " + out.tempPath().string() + ": " + std::strerror(errno));
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) throw SystemError("cannot write " + out.tempPath().string() + ": " + std::strerror(errno));
  }
  out.commit(sync);
}

// "<name>.tmp-<pid>-<n>" → pid; 0 when `name` is not an AtomicOutput temporary.
static long temporaryPid(const std::string& name) {
  const size_t tag = name.rfind(".tmp-");
  if (tag == std::string::npos || tag == 0) return 0;
  const std::string rest = name.substr(tag + 5);
  const size_t dash = rest.find('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 == rest.size()) return 0;
  for (size_t i = 0; i < rest.size(); ++i)
    if (i != dash && !std::isdigit(static_cast<unsigned char>(rest[i]))) return 0;
  if (dash > 9) return 0;  // not a pid
  return std::stol(rest.substr(0, dash));
}

int removeStaleTemporaries(const fs::path& dir) {
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const long pid = temporaryPid(it->path().filename().string());
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    std::error_code type;
    if (!it->is_regular_file(type)) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

static fs::path executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

fs::path findDataFile(std::string_view relative) {
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("FALA_DATA_DIR"); env && *env) roots.emplace_back(env);
  if (const fs::path exe = executableDir(); !exe.empty())
    roots.push_back(exe.parent_path() / "share" / "fala");
  roots.emplace_back(FALA_INSTALL_DATA_DIR);
  roots.emplace_back(FALA_SOURCE_DATA_DIR);
  std::string searched;
  for (const fs::path& root : roots) {
    const fs::path candidate = root / fs::path(relative);
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate;
    searched += "\n  " + candidate.string();
  }
  throw SystemError(std::string(relative) +
                    ": bundled data file not found (an incomplete installation); searched:" + searched +
                    "\n(set FALA_DATA_DIR to the folder holding fala's data/)");
}

std::string sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1 ||
      EVP_DigestUpdate(ctx.get(), bytes.data(), bytes.size()) != 1 ||
      EVP_DigestFinal_ex(ctx.get(), digest, &len) != 1) {
    throw SystemError("SHA-256 computation failed");
  }
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned i = 0; i < len; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

std::string sha256File(const fs::path& path) {
  return sha256Hex(readFile(path));
}

}  // namespace fala
