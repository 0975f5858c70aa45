// The start-up check of a stimulus set against its manifest without hashing
// every file on every start (docs/session-gui.md, "Start-up"): each file is
// hashed in full once and recorded with its size, mtime and inode (the study
// database's stimulus_checks); a later start checks those by stat() only, and
// re-hashes the files in a background thread in the subject's schedule order;
// before each trial its file is checked again (stat, and the background's
// verdict, hashing it at once when the background has not reached it yet).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fala/experiment/stimulus.h"

namespace fala::experiment {

/// What stat() says of a file: a change of any of them means it must be hashed again.
struct FileStamp {
  int64_t size = 0;
  int64_t mtime_ns = 0;
  int64_t inode = 0;
  bool operator==(const FileStamp&) const = default;
};
/// The file's stamp; empty when it does not exist or is not a regular file.
std::optional<FileStamp> fileStamp(const std::filesystem::path& path);

/// One file as last hashed in full (a stimulus_checks row).
struct StimulusCheckRecord {
  std::string file;  ///< relative to the set's folder, as in the manifest
  FileStamp stamp;
  std::string sha256;
};

class StimulusChecker {
 public:
  /// `known`: the records of earlier full checks (Store::stimulusChecks()).
  StimulusChecker(std::filesystem::path dir, std::vector<Stimulus> stimuli,
                  std::map<std::string, StimulusCheckRecord> known, bool ignoreKnown = false);
  ~StimulusChecker();
  StimulusChecker(const StimulusChecker&) = delete;
  StimulusChecker& operator=(const StimulusChecker&) = delete;

  /// Checks every file: one whose stamp and manifest hash equal its record is
  /// taken as checked for now (its full hash follows in the background);
  /// every other one is hashed in full here. Calls `progress(done, total)`
  /// after each file (from this thread). Throws InputError listing every
  /// missing or changed file (the session cannot start). Returns the records
  /// of the files hashed here, to be stored.
  std::vector<StimulusCheckRecord> checkAtStart(const std::function<void(size_t, size_t)>& progress = {});
  /// Makes a running checkAtStart return after the file it is hashing (the
  /// window was closed), and stops the background.
  void cancel() { stop_ = true; }
  /// Files hashed in full by checkAtStart (the rest were checked by stamp).
  size_t hashedAtStart() const { return hashedAtStart_; }

  /// Hashes the files checked by stamp only on a background thread, those of
  /// `order` first (the subject's coming trials), then the others.
  void startBackground(const std::vector<std::string>& order);
  /// "" when `file` may be played: its stamp is the one checked and its full
  /// hash (the background's, or computed here when not yet done) matches the
  /// manifest. Otherwise what is wrong, naming the file.
  std::string verify(const std::string& file);
  /// Files whose full hash is known (at start or in the background).
  size_t fullyChecked() const;

 private:
  struct Entry {
    Stimulus stimulus;
    std::optional<FileStamp> stamp;  ///< as checked at start
    enum class State { Pending, Good, Bad } state = State::Pending;
    std::string problem;
  };
  std::string hashAndJudge(Entry& e);
  void run(std::vector<std::string> order);

  std::filesystem::path dir_;
  std::map<std::string, StimulusCheckRecord> known_;
  bool ignoreKnown_;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> manifestOrder_;
  size_t hashedAtStart_ = 0;
  mutable std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace fala::experiment
