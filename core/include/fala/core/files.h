// File helpers: whole-file reads with clear errors, atomic writes, data lookup.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace fala {

/// Reads a whole file as bytes. Throws InputError naming the file when it
/// cannot be opened or read.
std::string readFile(const std::filesystem::path& path);

/// When an atomic output reaches the disk: at once (fsync of the file and its
/// folder at commit), or deferred to a later syncFilesystem() — for the many
/// files of a resumable build, whose resume check re-hashes each file against
/// its journal entry, so a file lost or torn by a power cut is built again.
enum class Sync { Now, Deferred };

/// Writes `bytes` to `path` atomically (temporary sibling, fsync, rename).
void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes, Sync sync = Sync::Now);

/// Flushes every file of the filesystem holding `dir` to the disk (syncfs):
/// one wait for all the Sync::Deferred outputs written there. SystemError on failure.
void syncFilesystem(const std::filesystem::path& dir);

/// An output file that appears under its final name only after commit().
/// Until then it lives as "<name>.tmp-<pid>-<n>" beside the target; if the
/// object is destroyed without commit() (an exception, say) the temporary is
/// removed, so no partial output ever looks complete.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path target);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  /// Path to write to (the temporary).
  const std::filesystem::path& tempPath() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// fsyncs the temporary and renames it onto the target (then fsyncs the
  /// folder); with Sync::Deferred only renames.
  void commit(Sync sync = Sync::Now);

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

/// Removes the temporaries that AtomicOutput left in `dir` (files named
/// "<name>.tmp-<pid>-<n>") when process <pid> no longer runs on this machine:
/// what a killed run left behind. Temporaries of live processes, and any other
/// file, are kept. Returns the number removed.
int removeStaleTemporaries(const std::filesystem::path& dir);

/// Finds a bundled data file (e.g. "visemes/cdv.toml"). Search order:
/// $FALA_DATA_DIR, <executable dir>/../share/fala, the source tree's data/.
/// Throws SystemError (the environment: an incomplete installation) listing
/// the places searched when none has it.
std::filesystem::path findDataFile(std::string_view relative);

/// Lowercase hex SHA-256 of bytes / of a file's contents.
std::string sha256Hex(std::string_view bytes);
std::string sha256File(const std::filesystem::path& path);

}  // namespace fala
