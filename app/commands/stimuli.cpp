// `fala stimuli build <protocol> -o <dir>`: the stimulus set of a protocol.
//
// `fala stimuli verify <dir>`, `fala stimuli merge <dir>`.
//
// Builds the clean speech, the noisy audio masters of every item × SNR
// (docs/stimuli.md), the clips of the `audio-only`, `talking-head`
// and `video` conditions and manifest.csv / manifest.json. Resumable (a
// per-file journal), parallel (--jobs) and splittable (--shard K/N).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <signal.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "fala/compose/talking_head.h"
#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/version.h"
#include "fala/face/default_head.h"
#include "fala/media/clip.h"
#include "fala/media/clip_reader.h"
#include "fala/render/offscreen_renderer.h"
#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/recordings.h"
#include "fala/stimuli/talking_head_frames.h"
#include "fala/stimuli/verify.h"

#include "commands/progress.h"
#include "commands/registry.h"

namespace fala::cli {
namespace {
namespace fs = std::filesystem;
using namespace fala::stimuli;

struct BuildOptions {
  std::string protocol;
  std::string outDir;
  int jobs = 2;
  std::string shard = "1/1";
};

// Audio-only clips share the picture format of the set's first video or
// talking-head condition, so that the screen looks the same in every condition.
media::VideoFormat stillFormat(const Protocol& p) {
  media::VideoFormat format;
  for (const Condition& c : p.conditions)
    if (c.kind != ConditionKind::AudioOnly) {
      format.width = c.width;
      format.height = c.height;
      format.fps = media::FrameRate::fromDouble(c.fps);
      break;
    }
  return format;
}

// The still of an audio-only condition: black, or the default head at rest.
render::Image stillFrame(StillFrame still, const media::VideoFormat& format) {
  if (still == StillFrame::Blank) {
    render::Image image{format.width, format.height, {}};
    image.rgba.assign(static_cast<size_t>(format.width) * format.height * 4, 0);
    for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
  }
  const face::DefaultHead head = face::makeDefaultHead();
  render::OffscreenOptions options;
  options.width = format.width;
  options.height = format.height;
  render::OffscreenRenderer renderer(options);
  renderer.setMesh(head.mesh);
  return renderer.render(render::frameFace(head.landmarks, renderer.aspect()));
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// One file of the set with everything the manifest says about it.
nlohmann::json rowJson(const Protocol& p, const std::string& file, size_t i, size_t j, size_t c,
                       const MixRecord& m, const std::string& cleanSpeech, const std::string& master,
                       const std::string& sha256, int64_t videoFrames) {
  const Condition& cond = p.conditions[c];
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const bool th = cond.kind == ConditionKind::TalkingHead;
  return {{"file", file},
          {"order", (i * p.noise.snrs_db.size() + j) * p.conditions.size() + c},
          {"item", p.items[i].id},
          {"condition", cond.id},
          {"kind", th                                  ? "talking-head"
                   : cond.kind == ConditionKind::Video ? "video"
                                                       : "audio-only"},
          {"model", th ? nlohmann::json(cond.model) : nlohmann::json(nullptr)},
          {"head", th ? nlohmann::json(cond.head) : nlohmann::json(nullptr)},
          {"video_frames", videoFrames},
          {"target_snr_db", m.targetSnr_db},
          {"measured_snr_db", m.masterSnr_db},
          {"carrier_snr_db", num(m.carrierSnr_db)},
          {"speech_rms_dbfs", m.speechRms_dbfs},
          {"noise_rms_dbfs", m.noiseRms_dbfs},
          {"peak_dbfs", m.peak_dbfs},
          {"global_gain", m.globalGain},
          {"speech_gain", m.speechGain},
          {"noise_amplitude", m.noiseAmplitude},
          {"noise_seed", std::to_string(m.seed)},
          {"sample_rate", m.sampleRate},
          {"frames", m.frames},
          {"speech_offset_samples", m.speechOffset},
          {"logatome_start_sample", m.logatome.start},
          {"logatome_end_sample", m.logatome.end},
          {"logatome_start_s", m.logatome.start_s},
          {"logatome_end_s", m.logatome.end_s},
          {"duration_s", m.duration_s()},
          {"clean_speech", cleanSpeech},
          {"master", master},
          {"sha256", sha256}};
}

std::string csvOf(const nlohmann::json& manifest) {
  static const char* const kColumns[] = {"file",
                                         "item",
                                         "condition",
                                         "kind",
                                         "model",
                                         "head",
                                         "target_snr_db",
                                         "measured_snr_db",
                                         "carrier_snr_db",
                                         "speech_rms_dbfs",
                                         "noise_rms_dbfs",
                                         "peak_dbfs",
                                         "global_gain",
                                         "noise_seed",
                                         "logatome_start_sample",
                                         "logatome_end_sample",
                                         "logatome_start_s",
                                         "logatome_end_s",
                                         "duration_s",
                                         "sha256"};
  std::string out;
  for (const char* c : kColumns) out += std::string(c) + ",";
  out += "fala_version,protocol_sha256\n";
  const std::string tail = manifest.at("fala_version").get<std::string>() + "," +
                           manifest.at("protocol_sha256").get<std::string>() + "\n";
  for (const nlohmann::json& r : manifest.at("files")) {
    for (const char* c : kColumns) {
      const nlohmann::json& v = r.at(c);
      if (v.is_string())
        out += v.get<std::string>();
      else if (v.is_number_integer())
        out += std::to_string(v.get<int64_t>());
      else if (v.is_number())
        out += fixed(v.get<double>(), std::string(c) == "global_gain" ? 9 : 6);
      out += ",";
    }
    out += tail;
  }
  return out;
}

nlohmann::json manifestHeader(const Protocol& p, const AudioSet& set) {
  return {{"fala_version", versionString()},
          {"fala_commit", gitCommit()},
          {"protocol", p.path.filename().string()},
          {"protocol_sha256", p.hash},
          {"study_id", p.study.id},
          {"study_seed", std::to_string(p.study.seed)},
          {"global_gain", set.globalGain()},
          {"set_peak_at_unit_gain", set.setPeakAtUnitGain()},
          {"peak_limit_dbfs", p.levels.peakLimit_dbfs},
          {"pending_conditions", nlohmann::json::array()}};
}

void writeManifest(const fs::path& dir, nlohmann::json manifest) {
  auto& files = manifest["files"];
  std::sort(files.begin(), files.end(),
            [](const nlohmann::json& a, const nlohmann::json& b) { return a.at("order") < b.at("order"); });
  writeFileAtomic(dir / "manifest.json", manifest.dump(2) + "\n");
  writeFileAtomic(dir / "manifest.csv", csvOf(manifest));
}

// ---- Resume: a per-file journal ------------------------------------------
// `.journal/<file>.sha256` is written (atomically) only after <file> is
// complete under its name, with what it was made from (protocol hash, fala
// version, SHA-256 of the item's clean speech, TextGrid and recorded video).
// A file counts as done when both exist, the file's SHA-256 equals the
// journal's and its inputs are the current ones; anything else is redone.
fs::path journalOf(const fs::path& dir, const std::string& rel) {
  return dir / ".journal" / (rel + ".sha256");
}

std::optional<std::string> doneSha(const fs::path& dir, const std::string& rel, const std::string& inputs) {
  const fs::path file = dir / rel, journal = journalOf(dir, rel);
  if (!fs::exists(file) || !fs::exists(journal)) return std::nullopt;
  const std::string recorded = readFile(journal);
  const std::string actual = sha256File(file);
  return recorded == actual + "\n" + inputs ? std::optional<std::string>(actual) : std::nullopt;
}

std::string recordDone(const fs::path& dir, const std::string& rel, const std::string& inputs) {
  const std::string sha = sha256File(dir / rel);
  fs::create_directories(journalOf(dir, rel).parent_path());
  writeFileAtomic(journalOf(dir, rel), sha + "\n" + inputs);
  return sha;
}

// What every file of item i is made from (journal entries, above).
std::string itemInputs(const Protocol& p, const CleanSpeech& s) {
  std::string inputs = "protocol " + p.hash + "\nfala " + versionString() + "\nspeech " + sha256File(s.wav) +
                       " " + sha256File(s.textgrid) + "\n";
  if (p.speech.source == SpeechSource::Recordings)
    if (const auto video = recordingFiles(p, p.items[s.itemIndex]).video)
      inputs += "video " + sha256File(*video) + "\n";
  return inputs;
}

// Temporaries of an interrupted writer ("<name>.tmp-<pid>-<n>", fala::AtomicOutput).
// Only this target's own are removed: other shards may be writing theirs.
void removeStaleTemporaries(const fs::path& target) {
  if (!fs::exists(target.parent_path())) return;
  const std::string prefix = target.filename().string() + ".tmp-";
  for (const auto& e : fs::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) fs::remove(e.path());
}

// A single (unsharded) builder owns its folder: every temporary whose writer
// process is gone (a killed build) is removed, wherever it lies. A sharded
// build cannot tell another host's live writer from a dead one, so it removes
// only its own targets' temporaries (removeStaleTemporaries).
void removeDeadWritersTemporaries(const fs::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const size_t at = name.rfind(".tmp-");
    if (at == std::string::npos) continue;
    const long pid = std::strtol(name.c_str() + at + 5, nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ec;
      fs::remove(e.path(), ec);
    }
  }
}

// ---- Work units ------------------------------------------------------------
// An item's "audio" unit makes its masters and audio-only clips; an item ×
// talking-head (or video) condition unit renders the head (or decodes the
// recording) once and writes it for every SNR.
struct Unit {
  size_t item = 0;
  std::optional<size_t> condition;  ///< talking-head or video condition; none = the audio unit
};

std::vector<Unit> allUnits(const Protocol& p) {
  std::vector<Unit> units;
  for (size_t i = 0; i < p.items.size(); ++i) {
    units.push_back({i, std::nullopt});
    for (size_t c = 0; c < p.conditions.size(); ++c)
      if (p.conditions[c].kind != ConditionKind::AudioOnly) units.push_back({i, c});
  }
  return units;
}

struct Shard {
  int k = 1, n = 1;
};

Shard parseShard(const std::string& text) {
  Shard s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.k >> slash >> s.n) || slash != '/' || !in.eof() || s.n < 1 || s.k < 1 || s.k > s.n)
    throw InputError({"", 0, "--shard"}, "expected K/N with 1 <= K <= N, e.g. 2/8; got '" + text + "'");
  return s;
}

// Per worker thread: one TalkingHead (its own EGL context) per head × size.
class HeadCache {
 public:
  compose::TalkingHead& get(const Condition& c) {
    const std::string key = c.head + "@" + std::to_string(c.width) + "x" + std::to_string(c.height);
    auto it = heads_.find(key);
    if (it == heads_.end()) {
      compose::Head head = compose::loadHead(c.head == "default" ? "default" : c.headPath.string());
      const bool isDefault = c.head == "default";
      auto th =
          std::make_unique<compose::TalkingHead>(std::move(head), compose::FrameSize{c.width, c.height});
      th->setCullBackFaces(isDefault);
      it = heads_.emplace(key, std::move(th)).first;
    }
    return *it->second;
  }

 private:
  std::map<std::string, std::unique_ptr<compose::TalkingHead>> heads_;
};

visemes::VisemeModel modelOf(const Protocol& p, const Condition& c) {
  if (c.model == "cdv" || c.model == "civ") return visemes::VisemeModel::builtin(c.model);
  return visemes::VisemeModel::load(p.path.parent_path() / c.model);
}

struct BuildContext {
  const Protocol& p;
  const AudioSet& set;
  fs::path dir;
  media::VideoFormat stillFormat;
  std::vector<render::Image> stills;
  std::vector<std::string> inputs;  ///< per item: itemInputs()
  std::string cleanSpeech(size_t i) const {
    return fs::proximate(fs::absolute(set.speech()[i].wav), fs::absolute(dir)).generic_string();
  }
  std::string masterName(size_t i, size_t j) const {
    return "masters/" + p.items[i].id + "_" + snrLabel(p.noise.snrs_db[j]) + ".wav";
  }
};

void writeClip(const fs::path& path, const media::VideoFormat& format, const media::AudioBuffer& audio,
               const std::function<std::span<const uint8_t>(int64_t)>& frame) {
  removeStaleTemporaries(path);
  media::ClipWriter writer(path, format, audio);
  for (int64_t k = 0; k < writer.framesExpected(); ++k) writer.writeFrame(frame(k));
  writer.finish();
}

std::vector<nlohmann::json> buildAudioUnit(const BuildContext& x, size_t i) {
  std::vector<nlohmann::json> rows;
  for (size_t j = 0; j < x.set.snrCount(); ++j) {
    const AudioStimulus a = x.set.render(i, j);
    const std::string master = x.masterName(i, j);
    if (!doneSha(x.dir, master, x.inputs[i])) {
      removeStaleTemporaries(x.dir / master);
      media::writeWav(x.dir / master, a.master);
      recordDone(x.dir, master, x.inputs[i]);
    }
    const int64_t frames = media::framesCovering(a.master, x.stillFormat.fps);
    for (size_t c = 0; c < x.p.conditions.size(); ++c) {
      const Condition& cond = x.p.conditions[c];
      if (cond.kind != ConditionKind::AudioOnly) continue;
      const std::string name = stimulusFileName(x.p, x.p.items[i], x.p.noise.snrs_db[j], cond);
      std::optional<std::string> sha = doneSha(x.dir, name, x.inputs[i]);
      if (!sha) {
        writeClip(x.dir / name, x.stillFormat, a.master,
                  [&](int64_t) { return std::span<const uint8_t>(x.stills[c].rgba); });
        sha = recordDone(x.dir, name, x.inputs[i]);
      }
      rows.push_back(rowJson(x.p, name, i, j, c, a.record, x.cleanSpeech(i), master, *sha, frames));
    }
  }
  return rows;
}

// The recorded speaker's frames on the mix clock. The recording's video and
// its WAV start at the same instant (the WAV is the video's own sound track),
// so output frame k at k / fps shows the source frame at k / fps − lead-in:
// floor of that time × the source's fps, holding the first frame before it
// and the last one after the recording's end (trimmed to the mix's length).
std::vector<std::vector<uint8_t>> recordedFrames(const Protocol& p, size_t i, const Condition& cond,
                                                 double lead_s, media::FrameRate fps, int64_t count) {
  const fs::path path = *recordingFiles(p, p.items[i]).video;
  media::ClipReader reader(path);
  const media::ClipInfo info = reader.info();
  if (info.width != cond.width || info.height != cond.height)
    throw InputError({path.string(), 0, "size"}, "the recording is " + std::to_string(info.width) + "x" +
                                                     std::to_string(info.height) + ", condition \"" +
                                                     cond.id + "\" wants " + std::to_string(cond.width) +
                                                     "x" + std::to_string(cond.height));
  std::vector<std::vector<uint8_t>> source;
  for (media::VideoFrame f; reader.nextFrame(f);) source.push_back(f.rgba);
  if (source.empty()) throw InputError({path.string(), 0, ""}, "the recording has no video frames");
  std::vector<std::vector<uint8_t>> frames;
  frames.reserve(static_cast<size_t>(count));
  for (int64_t k = 0; k < count; ++k) {
    const double tau = fps.frameTime_s(k) - lead_s;
    const auto n = static_cast<int64_t>(std::floor(tau * info.fps.fps() + 1e-9));
    frames.push_back(
        source[static_cast<size_t>(std::clamp<int64_t>(n, 0, static_cast<int64_t>(source.size()) - 1))]);
  }
  return frames;
}

// The pictures are made once for the item (kept in memory: the talking head
// rendered, or the recording decoded and aligned), then each SNR's clip is
// encoded from the same frames with that SNR's master audio.
std::vector<nlohmann::json> buildPictureUnit(const BuildContext& x, size_t i, size_t c, HeadCache& heads) {
  const Condition& cond = x.p.conditions[c];
  media::VideoFormat format;
  format.width = cond.width;
  format.height = cond.height;
  format.fps = media::FrameRate::fromDouble(cond.fps);
  std::vector<std::vector<uint8_t>> frames;
  std::vector<nlohmann::json> rows;
  for (size_t j = 0; j < x.set.snrCount(); ++j) {
    const AudioStimulus a = x.set.render(i, j);
    const std::string name = stimulusFileName(x.p, x.p.items[i], x.p.noise.snrs_db[j], cond);
    const int64_t count = media::framesCovering(a.master, format.fps);
    std::optional<std::string> sha = doneSha(x.dir, name, x.inputs[i]);
    if (!sha) {
      if (frames.empty()) {
        const CleanSpeech& s = x.set.speech()[i];
        const double lead_s = static_cast<double>(a.record.speechOffset) / a.record.sampleRate;
        frames = cond.kind == ConditionKind::Video
                     ? recordedFrames(x.p, i, cond, lead_s, format.fps, count)
                     : renderTalkingHeadFrames(heads.get(cond), shiftedTranscription(s.transcription, lead_s),
                                               modelOf(x.p, cond), format.fps, count);
      }
      writeClip(x.dir / name, format, a.master,
                [&](int64_t k) { return std::span<const uint8_t>(frames[static_cast<size_t>(k)]); });
      sha = recordDone(x.dir, name, x.inputs[i]);
    }
    rows.push_back(rowJson(x.p, name, i, j, c, a.record, x.cleanSpeech(i), x.masterName(i, j), *sha, count));
  }
  return rows;
}

fs::path shardManifest(const fs::path& dir, int k, int n) {
  return dir / ("manifest.shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".json");
}

// Merges the shard manifests of an N-shard build once all N are present.
// Returns false (and writes nothing) while some are missing.
bool mergeShards(const fs::path& dir, int n, bool quiet) {
  nlohmann::json merged;
  for (int k = 1; k <= n; ++k) {
    const fs::path path = shardManifest(dir, k, n);
    if (!fs::exists(path)) {
      if (!quiet)
        std::printf("shard %d/%d not built yet (%s missing)\n", k, n, path.filename().string().c_str());
      return false;
    }
    nlohmann::json shard = nlohmann::json::parse(readFile(path));
    if (merged.is_null()) {
      merged = shard;
      merged["files"] = nlohmann::json::array();
    } else if (shard.at("protocol_sha256") != merged.at("protocol_sha256")) {
      throw InputError({path.string(), 0, "protocol_sha256"},
                       "shard built from another protocol than shard 1");
    }
    for (auto& f : shard.at("files")) merged["files"].push_back(f);
  }
  merged.erase("shard");
  writeManifest(dir, merged);
  return true;
}

int mergeAny(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    int k = 0, n = 0;
    if (std::sscanf(e.path().filename().string().c_str(), "manifest.shard-%d-of-%d.json", &k, &n) == 2)
      return n;
  }
  throw InputError({dir.string(), 0, ""}, "no shard manifests (manifest.shard-K-of-N.json) in this folder");
}

void runBuild(const BuildOptions& o) {
  const Protocol p = loadProtocol(o.protocol);
  const Shard shard = parseShard(o.shard);
  const fs::path dir = o.outDir;
  std::fprintf(stderr, "fala stimuli build: %s (%zu items x %zu SNRs x %zu conditions), shard %d/%d\n",
               p.study.id.c_str(), p.items.size(), p.noise.snrs_db.size(), p.conditions.size(), shard.k,
               shard.n);
  AudioSet set(p, prepareSpeech(p, dir / "speech"));  // recordings are checked before any output is made
  fs::create_directories(dir / "masters");
  std::fprintf(stderr, "  clean speech ready; global gain %.6f (%.2f dB), set peak at unit gain %.2f dBFS\n",
               set.globalGain(), 20 * std::log10(set.globalGain()), 20 * std::log10(set.setPeakAtUnitGain()));
  BuildContext x{p, set, dir, stillFormat(p), std::vector<render::Image>(p.conditions.size()), {}};
  for (const CleanSpeech& s : set.speech()) x.inputs.push_back(itemInputs(p, s));
  for (size_t c = 0; c < p.conditions.size(); ++c)
    if (p.conditions[c].kind == ConditionKind::AudioOnly)
      x.stills[c] = stillFrame(p.conditions[c].still, x.stillFormat);

  if (shard.n == 1) removeDeadWritersTemporaries(dir);
  std::vector<Unit> units;  // deterministic split: unit u belongs to shard (u mod N) + 1
  const std::vector<Unit> every = allUnits(p);
  for (size_t u = 0; u < every.size(); ++u)
    if (static_cast<int>(u % static_cast<size_t>(shard.n)) == shard.k - 1) units.push_back(every[u]);

  std::vector<std::vector<nlohmann::json>> results(units.size());
  std::atomic<size_t> next{0};
  size_t done = 0;
  std::mutex mutex;
  std::exception_ptr error;
  ProgressBar bar("  building");
  auto worker = [&] {
    HeadCache heads;  // this thread's EGL contexts
    for (size_t t; (t = next++) < units.size();) {
      try {
        const Unit& u = units[t];
        results[t] =
            u.condition ? buildPictureUnit(x, u.item, *u.condition, heads) : buildAudioUnit(x, u.item);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        next = units.size();
      }
      std::lock_guard lock(mutex);
      bar.update(static_cast<int64_t>(++done), static_cast<int64_t>(units.size()));
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < std::max(1, o.jobs); ++k) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  bar.finish();
  if (error) std::rethrow_exception(error);

  nlohmann::json manifest = manifestHeader(p, set);
  manifest["files"] = nlohmann::json::array();
  for (auto& r : results)
    for (auto& row : r) manifest["files"].push_back(row);
  const size_t files = manifest["files"].size();
  if (shard.n == 1) {
    writeManifest(dir, manifest);
  } else {
    manifest["shard"] = std::to_string(shard.k) + "/" + std::to_string(shard.n);
    writeFileAtomic(shardManifest(dir, shard.k, shard.n), manifest.dump(2) + "\n");
    if (mergeShards(dir, shard.n, true))
      std::printf("all %d shards present: merged into manifest.csv/json\n", shard.n);
  }
  std::printf("%zu files (%zu work units) in %s\n", files, units.size(), dir.string().c_str());
}

void runVerify(const std::string& dir) {
  const VerifyReport report = verifySet(dir);
  for (const std::string& f : report.failures) std::printf("FAIL %s\n", f.c_str());
  std::printf("%zu files checked, %zu failures\n", report.filesChecked, report.failures.size());
  std::fflush(stdout);
  if (!report.ok()) std::exit(kFailure);
}

void setup(CLI::App& app) {
  CLI::App* stimuli = app.add_subcommand("stimuli", "Build and verify stimulus sets from a protocol");
  stimuli->require_subcommand(1);
  auto opts = std::make_shared<BuildOptions>();
  CLI::App* build = stimuli->add_subcommand(
      "build", "Clean speech, noisy masters per item x SNR, audio-only and talking-head clips, the manifest");
  build->add_option("protocol", opts->protocol, "Protocol file (TOML, see protocols/README.md)")->required();
  build->add_option("-o,--out", opts->outDir, "Output folder")->required();
  build->add_option("-j,--jobs", opts->jobs, "Parallel workers")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  build->add_option("--shard", opts->shard, "Build only part K of N (job arrays); the last shard merges")
      ->capture_default_str();
  build->callback([opts] { runBuild(*opts); });

  auto dir = std::make_shared<std::string>();
  CLI::App* verify = stimuli->add_subcommand(
      "verify", "Decode every file of a built set and measure it again; exit 1 listing every failure");
  verify->add_option("dir", *dir, "Folder of a built set (with manifest.json)")->required();
  verify->callback([dir] { runVerify(*dir); });

  auto mergeDir = std::make_shared<std::string>();
  CLI::App* merge = stimuli->add_subcommand("merge", "Merge the shard manifests of a --shard build");
  merge->add_option("dir", *mergeDir, "Folder of the set")->required();
  merge->callback([mergeDir] {
    if (!mergeShards(*mergeDir, mergeAny(*mergeDir), false)) std::exit(kFailure);
    std::printf("manifest.csv and manifest.json written in %s\n", mergeDir->c_str());
  });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
