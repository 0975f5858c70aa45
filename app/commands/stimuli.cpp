// `fala stimuli build <protocol> -o <dir>`: the stimulus set of a protocol.
//
// At this stage it builds the clean speech, the noisy audio masters of every
// item × SNR (docs/stimuli.md) and the clips of the `audio-only` conditions,
// with manifest.csv / manifest.json. The `video` and `talking-head`
// conditions are not built yet: the manifest lists them under
// "pending_conditions" and the command says so.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "fala/core/files.h"
#include "fala/core/version.h"
#include "fala/face/default_head.h"
#include "fala/media/clip.h"
#include "fala/render/offscreen_renderer.h"
#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/protocol.h"

#include "commands/registry.h"

namespace fala::cli {
namespace {
namespace fs = std::filesystem;
using namespace fala::stimuli;

struct BuildOptions {
  std::string protocol;
  std::string outDir;
  int jobs = 2;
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

struct FileRow {
  std::string file, item, condition;
  double snr_db = 0;
  MixRecord record;
  std::string sha256;
};

nlohmann::json toJson(const FileRow& r) {
  const MixRecord& m = r.record;
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"file", r.file},
          {"item", r.item},
          {"condition", r.condition},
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
          {"speech_offset_samples", m.speechOffset},
          {"logatome_start_sample", m.logatome.start},
          {"logatome_end_sample", m.logatome.end},
          {"logatome_start_s", m.logatome.start_s},
          {"logatome_end_s", m.logatome.end_s},
          {"duration_s", m.duration_s()},
          {"sha256", r.sha256}};
}

std::string csvOf(const std::vector<FileRow>& rows, const Protocol& p) {
  std::string out =
      "file,item,condition,target_snr_db,measured_snr_db,carrier_snr_db,speech_rms_dbfs,noise_rms_dbfs,peak_"
      "dbfs,"
      "global_gain,noise_seed,logatome_start_sample,logatome_end_sample,logatome_start_s,logatome_end_s,"
      "duration_s,"
      "sha256,fala_version,protocol_sha256\n";
  for (const FileRow& r : rows) {
    const MixRecord& m = r.record;
    out += r.file + "," + r.item + "," + r.condition + "," + fixed(m.targetSnr_db, 3) + "," +
           fixed(m.masterSnr_db, 4) + "," + fixed(m.carrierSnr_db, 4) + "," + fixed(m.speechRms_dbfs, 4) +
           "," + fixed(m.noiseRms_dbfs, 4) + "," + fixed(m.peak_dbfs, 4) + "," + fixed(m.globalGain, 9) +
           "," + std::to_string(m.seed) + "," + std::to_string(m.logatome.start) + "," +
           std::to_string(m.logatome.end) + "," + fixed(m.logatome.start_s, 6) + "," +
           fixed(m.logatome.end_s, 6) + "," + fixed(m.duration_s(), 6) + "," + r.sha256 + "," +
           versionString() + "," + p.hash + "\n";
  }
  return out;
}

void writeManifest(const fs::path& dir, const Protocol& p, const AudioSet& set,
                   const std::vector<FileRow>& rows) {
  nlohmann::json pending = nlohmann::json::array();
  for (const Condition& c : p.conditions)
    if (c.kind != ConditionKind::AudioOnly) pending.push_back(c.id);
  nlohmann::json files = nlohmann::json::array();
  for (const FileRow& r : rows) files.push_back(toJson(r));
  const nlohmann::json manifest = {{"fala_version", versionString()},
                                   {"fala_commit", gitCommit()},
                                   {"protocol", p.path.filename().string()},
                                   {"protocol_sha256", p.hash},
                                   {"study_id", p.study.id},
                                   {"study_seed", std::to_string(p.study.seed)},
                                   {"global_gain", set.globalGain()},
                                   {"set_peak_at_unit_gain", set.setPeakAtUnitGain()},
                                   {"peak_limit_dbfs", p.levels.peakLimit_dbfs},
                                   {"pending_conditions", pending},
                                   {"files", files}};
  writeFileAtomic(dir / "manifest.json", manifest.dump(2) + "\n");
  writeFileAtomic(dir / "manifest.csv", csvOf(rows, p));
}

// One item × SNR: its master WAV and a clip per audio-only condition.
std::vector<FileRow> buildOne(const Protocol& p, const AudioSet& set, size_t i, size_t j, const fs::path& dir,
                              const media::VideoFormat& format, const std::vector<render::Image>& stills) {
  const AudioStimulus a = set.render(i, j);
  const Item& item = p.items[i];
  media::writeWav(dir / "masters" / (item.id + "_" + snrLabel(p.noise.snrs_db[j]) + ".wav"), a.master);
  std::vector<FileRow> rows;
  for (size_t c = 0; c < p.conditions.size(); ++c) {
    const Condition& condition = p.conditions[c];
    if (condition.kind != ConditionKind::AudioOnly) continue;
    const std::string name = stimulusFileName(p, item, p.noise.snrs_db[j], condition);
    media::ClipWriter writer(dir / name, format, a.master);
    for (int64_t k = 0; k < writer.framesExpected(); ++k) writer.writeFrame(stills[c].rgba);
    writer.finish();
    rows.push_back({name, item.id, condition.id, p.noise.snrs_db[j], a.record, sha256File(dir / name)});
  }
  return rows;
}

void runBuild(const BuildOptions& o) {
  const Protocol p = loadProtocol(o.protocol);
  const fs::path dir = o.outDir;
  std::fprintf(stderr, "fala stimuli build: %s (%zu items x %zu SNRs x %zu conditions)\n", p.study.id.c_str(),
               p.items.size(), p.noise.snrs_db.size(), p.conditions.size());
  AudioSet set(p, prepareSpeech(p, dir / "speech"));  // recordings are checked before any output is made
  fs::create_directories(dir / "masters");
  std::fprintf(stderr, "  clean speech ready; global gain %.6f (%.2f dB), set peak at unit gain %.2f dBFS\n",
               set.globalGain(), 20 * std::log10(set.globalGain()), 20 * std::log10(set.setPeakAtUnitGain()));
  const media::VideoFormat format = stillFormat(p);
  std::vector<render::Image> stills(p.conditions.size());
  for (size_t c = 0; c < p.conditions.size(); ++c)
    if (p.conditions[c].kind == ConditionKind::AudioOnly)
      stills[c] = stillFrame(p.conditions[c].still, format);

  const size_t total = set.itemCount() * set.snrCount();
  std::vector<std::vector<FileRow>> results(total);
  std::atomic<size_t> next{0}, done{0};
  std::mutex errorMutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (size_t t; (t = next++) < total;) {
      try {
        results[t] = buildOne(p, set, t / set.snrCount(), t % set.snrCount(), dir, format, stills);
      } catch (...) {
        std::lock_guard lock(errorMutex);
        if (!error) error = std::current_exception();
        next = total;
      }
      std::fprintf(stderr, "\r  [%zu/%zu] item x SNR", ++done, total);
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < std::max(1, o.jobs); ++k) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  std::fprintf(stderr, "\n");
  if (error) std::rethrow_exception(error);
  std::vector<FileRow> rows;
  for (auto& r : results) rows.insert(rows.end(), r.begin(), r.end());
  writeManifest(dir, p, set, rows);
  std::printf("%zu audio-only files, %zu masters, manifest.csv and manifest.json in %s\n", rows.size(), total,
              dir.string().c_str());
  for (const Condition& c : p.conditions)
    if (c.kind != ConditionKind::AudioOnly)
      std::printf(
          "condition \"%s\" (%s) not built: video and talking-head conditions are not implemented yet\n",
          c.id.c_str(), c.kind == ConditionKind::Video ? "video" : "talking-head");
}

void setup(CLI::App& app) {
  CLI::App* stimuli = app.add_subcommand("stimuli", "Build stimulus sets from a protocol");
  stimuli->require_subcommand(1);
  auto opts = std::make_shared<BuildOptions>();
  CLI::App* build = stimuli->add_subcommand(
      "build",
      "Clean speech, noisy masters per item x SNR, audio-only clips and the manifest (video and "
      "talking-head conditions: not yet)");
  build->add_option("protocol", opts->protocol, "Protocol file (TOML, see protocols/README.md)")->required();
  build->add_option("-o,--out", opts->outDir, "Output folder")->required();
  build->add_option("-j,--jobs", opts->jobs, "Parallel workers")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  build->callback([opts] { runBuild(*opts); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
