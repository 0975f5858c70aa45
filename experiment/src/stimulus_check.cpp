#include "fala/experiment/stimulus_check.h"

#include <sys/stat.h>

#include <set>

#include "fala/core/error.h"
#include "fala/core/files.h"

namespace fala::experiment {
namespace fs = std::filesystem;

std::optional<FileStamp> fileStamp(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  FileStamp s;
  s.size = static_cast<int64_t>(st.st_size);
  s.mtime_ns = static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  s.inode = static_cast<int64_t>(st.st_ino);
  return s;
}

StimulusChecker::StimulusChecker(fs::path dir, std::vector<Stimulus> stimuli,
                                 std::map<std::string, StimulusCheckRecord> known, bool ignoreKnown)
    : dir_(std::move(dir)), known_(std::move(known)), ignoreKnown_(ignoreKnown) {
  for (Stimulus& s : stimuli) {
    manifestOrder_.push_back(s.file);
    entries_[s.file].stimulus = std::move(s);
  }
}

StimulusChecker::~StimulusChecker() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::string StimulusChecker::hashAndJudge(Entry& e) {
  // Hashed outside the lock; the caller records the verdict.
  return sha256File(dir_ / e.stimulus.file) == e.stimulus.sha256
             ? std::string()
             : "changed since the build (sha256 differs): " + e.stimulus.file;
}

std::vector<StimulusCheckRecord> StimulusChecker::checkAtStart(
    const std::function<void(size_t, size_t)>& progress) {
  std::vector<StimulusCheckRecord> hashed;
  std::string problems;
  size_t count = 0, done = 0;
  for (const std::string& file : manifestOrder_) {
    if (stop_) return hashed;  // cancelled: nothing starts
    Entry& e = entries_[file];
    e.stamp = fileStamp(dir_ / file);
    if (!e.stamp) {
      problems += "\n  missing: " + file;
      ++count;
    } else {
      const auto it = known_.find(file);
      const bool sameAsChecked = !ignoreKnown_ && it != known_.end() && it->second.stamp == *e.stamp &&
                                 it->second.sha256 == e.stimulus.sha256;
      if (!sameAsChecked) {
        const std::string problem = hashAndJudge(e);
        ++hashedAtStart_;
        if (problem.empty()) {
          e.state = Entry::State::Good;
          hashed.push_back({file, *e.stamp, e.stimulus.sha256});
        } else {
          e.state = Entry::State::Bad;
          problems += "\n  " + problem;
          ++count;
        }
      }
    }
    if (progress) progress(++done, manifestOrder_.size());
  }
  if (count > 0)
    throw InputError({dir_.string()}, std::to_string(count) +
                                          " stimulus file(s) do not match the manifest; the "
                                          "session cannot start:" +
                                          problems +
                                          "\nRebuild the set (fala stimuli build) or restore the files.");
  return hashed;
}

void StimulusChecker::startBackground(const std::vector<std::string>& order) {
  if (thread_.joinable()) return;
  std::vector<std::string> all;
  std::set<std::string> seen;
  const std::vector<std::string>* lists[] = {&order, &manifestOrder_};
  for (const std::vector<std::string>* list : lists)
    for (const std::string& f : *list)
      if (entries_.count(f) && seen.insert(f).second) all.push_back(f);
  thread_ = std::thread([this, all = std::move(all)]() mutable { run(std::move(all)); });
}

void StimulusChecker::run(std::vector<std::string> order) {
  for (const std::string& file : order) {
    if (stop_) return;
    Entry* e = nullptr;
    {
      std::lock_guard lock(mutex_);
      e = &entries_.at(file);
      if (e->state != Entry::State::Pending) continue;
    }
    const std::string problem = hashAndJudge(*e);
    std::lock_guard lock(mutex_);
    if (e->state == Entry::State::Pending) {
      e->state = problem.empty() ? Entry::State::Good : Entry::State::Bad;
      e->problem = problem;
    }
  }
}

std::string StimulusChecker::verify(const std::string& file) {
  Entry* e = nullptr;
  {
    std::lock_guard lock(mutex_);
    const auto it = entries_.find(file);
    if (it == entries_.end()) return "not in the manifest: " + file;
    e = &it->second;
  }
  const std::optional<FileStamp> now = fileStamp(dir_ / file);
  if (!now) return "missing since the start-up check: " + file;
  if (!e->stamp || !(*now == *e->stamp))
    return "changed since the start-up check (size, modification time or inode differ): " + file;
  bool pending = false;
  {
    std::lock_guard lock(mutex_);
    pending = e->state == Entry::State::Pending;
  }
  if (pending) {
    // The background has not reached it: hash it now (a few ms for a clip).
    const std::string problem = hashAndJudge(*e);
    std::lock_guard lock(mutex_);
    if (e->state == Entry::State::Pending) {
      e->state = problem.empty() ? Entry::State::Good : Entry::State::Bad;
      e->problem = problem;
    }
  }
  std::lock_guard lock(mutex_);
  return e->state == Entry::State::Good ? std::string() : e->problem;
}

size_t StimulusChecker::fullyChecked() const {
  std::lock_guard lock(mutex_);
  size_t n = 0;
  for (const auto& [file, e] : entries_) n += e.state != Entry::State::Pending ? 1 : 0;
  return n;
}

}  // namespace fala::experiment
