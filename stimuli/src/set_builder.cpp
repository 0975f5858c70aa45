#include "fala/stimuli/set_builder.h"

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "fala/compose/talking_head.h"
#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/stimuli/build_journal.h"
#include "fala/stimuli/manifest.h"
#include "fala/stimuli/set_pictures.h"
#include "fala/stimuli/unit_builder.h"
#include "fala/visemes/viseme.h"

namespace fala::stimuli {
namespace fs = std::filesystem;

namespace {

double processCpu_s() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// Runs the units over `jobs` threads, each unit whole on one thread, in
// order of their index (so the expensive picture units spread over the
// workers as they come). Returns each unit's files, in unit order.
std::vector<std::vector<ManifestFile>> runUnits(const BuildContext& x, const std::vector<WorkUnit>& units,
                                                int jobs, const SetBuildObserver& observer,
                                                StageTimes& stages) {
  std::vector<std::vector<ManifestFile>> results(units.size());
  std::atomic<size_t> next{0};
  size_t done = 0;
  std::mutex mutex;
  std::exception_ptr error;
  auto worker = [&] {
    StageTimes mine;
    HeadCache heads;  // this thread's EGL contexts
    for (size_t t; (t = next++) < units.size();) {
      try {
        const WorkUnit& u = units[t];
        results[t] = u.condition ? buildPictureUnit(x, u.item, *u.condition, heads, &mine)
                                 : buildAudioUnit(x, u.item, &mine);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        next = units.size();
      }
      std::lock_guard lock(mutex);
      ++done;
      if (observer.onUnitDone) observer.onUnitDone(done, units.size());
    }
    std::lock_guard lock(mutex);
    stages.add(mine);
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < std::max(1, jobs); ++k) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

// Every head file of a talking-head condition is read (glTF and landmarks)
// before any speech is made or any output written: a missing or bad head is
// reported at once, not after the whole speech stage.
void checkHeads(const Protocol& p) {
  for (const Condition& c : p.conditions) {
    if (c.kind != ConditionKind::TalkingHead || c.head == "default") continue;
    std::error_code ec;
    if (!fs::is_regular_file(c.headPath, ec))
      throw InputError(
          {p.path.string(), c.line, "conditions." + c.id + ".head"},
          "head file \"" + c.headPath.string() +
              "\" not found (expected a glTF head, relative to the protocol's folder, or \"default\")");
    compose::loadHead(c.headPath.string());
  }
}

// Likewise every model file of a talking-head condition is loaded (a malformed
// one is an InputError naming the model file and its line).
void checkModels(const Protocol& p) {
  for (const Condition& c : p.conditions) {
    if (c.kind != ConditionKind::TalkingHead || c.modelPath.empty()) continue;
    std::error_code ec;
    if (!fs::is_regular_file(c.modelPath, ec))
      throw InputError(
          {p.path.string(), c.line, "conditions." + c.id + ".model"},
          "model file \"" + c.modelPath.string() +
              "\" not found (expected cdv, civ or a viseme model file relative to the protocol's "
              "folder)");
    visemes::VisemeModel::load(c.modelPath);
  }
}

}  // namespace

SetBuildReport buildSet(const SetBuildOptions& o, const SetBuildObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  const double cpuStart = processCpu_s();
  SetBuildReport report;
  report.jobs = std::max(1, o.jobs);
  report.sharded = o.shard.n > 1;
  const Protocol p = loadProtocol(o.protocol);
  checkHeads(p);
  checkModels(p);
  if (observer.onProtocol) observer.onProtocol(p, o.shard);
  const fs::path& dir = o.outDir;
  // The protocol travels with its set: sessions take their presentation
  // settings and answer labels from dir/protocol.toml (checked against the
  // manifest's protocol_hash), and the analysis its conditions and items.
  fs::create_directories(dir);
  writeFileAtomic(dir / "protocol.toml", readFile(o.protocol));
  std::vector<CleanSpeech> speech;
  {
    StageTimer timer(&report.stages, Stage::Speech);
    speech = prepareSpeech(p, dir / "speech");  // recordings are checked before any output is made
  }
  std::optional<AudioSet> set;
  {
    StageTimer timer(&report.stages, Stage::Mixing);
    set.emplace(p, std::move(speech));
  }
  fs::create_directories(dir / "masters");
  if (observer.onAudioSet) observer.onAudioSet(*set);

  BuildContext x{p, *set, dir, stillFormat(p), std::vector<render::Image>(p.conditions.size()), {}};
  {
    StageTimer timer(&report.stages, Stage::Hashing);
    for (const CleanSpeech& s : set->speech()) x.inputs.push_back(itemInputs(p, s));
  }
  {
    StageTimer timer(&report.stages, Stage::Rendering);
    for (size_t c = 0; c < p.conditions.size(); ++c)
      if (p.conditions[c].kind == ConditionKind::AudioOnly) {
        x.stills[c] = stillFrame(p.conditions[c].still, x.stillFormat);
        report.stages.count(Tally::FramesRendered);
      }
  }
  if (!report.sharded) removeDeadWritersTemporaries(dir);

  const std::vector<WorkUnit> units = shardUnits(p, o.shard);
  report.units = units.size();
  const auto results = runUnits(x, units, report.jobs, observer, report.stages);

  {
    StageTimer timer(&report.stages, Stage::Manifest);
    // The clips, masters and journal entries were written with Sync::Deferred:
    // they reach the disk here, once, before the manifest that lists them.
    syncFilesystem(dir);
    std::vector<ManifestFile> files;
    for (const auto& r : results) files.insert(files.end(), r.begin(), r.end());
    report.files = files.size();
    if (!report.sharded) {
      writeManifest(dir, manifestJson(p, *set, files));
    } else {
      writeFileAtomic(shardManifestPath(dir, o.shard), manifestJson(p, *set, files, o.shard.label()));
      report.merged = mergeShardManifests(dir, o.shard.n).merged;
    }
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.cpu_s = processCpu_s() - cpuStart;
  return report;
}

}  // namespace fala::stimuli
