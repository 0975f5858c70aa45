#include "fala/stimuli/manifest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/version.h"

namespace fala::stimuli {
namespace {
using nlohmann::json;

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The face-life schedule of a talking-head file (docs/face-life.md): what is
// on, the seed, and the blink onsets on the file's clock.
json faceLifeJson(const Protocol& p, const ManifestFile& f) {
  const motion::FaceLifeOptions o = faceLifeOptions(p, f.item);
  json j = {{"features", motion::describe(o)}, {"seed", std::to_string(o.seed)}};
  if (o.blinks) {
    j["blink_rate_per_min"] = o.blinkRate_per_min;
    json onsets = json::array();
    const motion::FaceLifeSchedule schedule = motion::FaceLifeSchedule::build(o, f.record.duration_s());
    for (const motion::Blink& b : schedule.blinks()) onsets.push_back(std::round(b.start_s * 1e4) / 1e4);
    j["blink_onsets_s"] = onsets;
  }
  return j;
}

// A clean clip of an adaptive set (docs/adaptive.md): no SNR, no noise, no
// master; the session mixes the noise at each trial's SNR.
json adaptiveRow(const Protocol& p, const ManifestFile& f, json row) {
  row["order"] = f.item * p.conditions.size() + f.condition;
  for (const char* key :
       {"target_snr_db", "measured_snr_db", "carrier_snr_db", "noise_rms_dbfs", "peak_dbfs", "noise_seed"})
    row[key] = nullptr;
  row.erase("noise_amplitude");
  row.erase("master");
  return row;
}

json rowJson(const Protocol& p, const ManifestFile& f) {
  const Condition& cond = p.conditions[f.condition];
  const MixRecord& m = f.record;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  const bool th = cond.kind == ConditionKind::TalkingHead;
  json row = {{"file", f.file},
              {"order", (f.item * p.noise.snrs_db.size() + f.snr) * p.conditions.size() + f.condition},
              {"item", p.items[f.item].id},
              {"condition", cond.id},
              {"kind", conditionKindName(cond.kind)},
              {"model", th ? json(cond.model) : json(nullptr)},
              {"head", th ? json(cond.head) : json(nullptr)},
              {"timing", th ? json(cond.timing) : json(nullptr)},
              {"msaa_samples", th ? json(cond.msaa) : json(nullptr)},
              {"video_frames", f.videoFrames},
              {"face_life", th ? json(faceLifeJson(p, f)) : json(nullptr)},
              {"camera", th ? json(p.face.camera) : json(nullptr)},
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
              {"clean_speech", f.cleanSpeech},
              {"master", f.master},
              {"sha256", f.sha256}};
  return p.procedure.adaptive() ? adaptiveRow(p, f, std::move(row)) : row;
}

}  // namespace

std::string manifestJson(const Protocol& p, const AudioSet& set, std::span<const ManifestFile> files,
                         const std::string& shard) {
  json manifest = {{"fala_version", versionString()},
                   {"fala_commit", gitCommit()},
                   {"protocol", p.path.filename().string()},
                   {"protocol_sha256", p.hash},
                   {"study_id", p.study.id},
                   {"study_seed", std::to_string(p.study.seed)},
                   {"global_gain", set.globalGain()},
                   {"set_peak_at_unit_gain", set.setPeakAtUnitGain()},
                   {"peak_limit_dbfs", p.levels.peakLimit_dbfs},
                   {"pending_conditions", json::array()}};
  if (p.procedure.adaptive()) {
    // The grid fixes the noise seeds and the global gain (docs/adaptive.md).
    manifest["procedure"] = "adaptive";
    manifest["adaptive_grid_db"] = p.noise.snrs_db;
  }
  manifest["files"] = json::array();
  for (const ManifestFile& f : files) manifest["files"].push_back(rowJson(p, f));
  if (!shard.empty()) manifest["shard"] = shard;
  return manifest.dump(2) + "\n";
}

std::string manifestCsv(const std::string& text) {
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
  const json manifest = json::parse(text);
  std::string out;
  for (const char* c : kColumns) out += std::string(c) + ",";
  out += "fala_version,protocol_sha256\n";
  const std::string tail = manifest.at("fala_version").get<std::string>() + "," +
                           manifest.at("protocol_sha256").get<std::string>() + "\n";
  for (const json& r : manifest.at("files")) {
    for (const char* c : kColumns) {
      const json& v = r.at(c);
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

namespace {
constexpr const char* kSelfHashKey = "manifest_sha256";

std::string contentHash(json manifest) {
  manifest.erase(kSelfHashKey);
  return sha256Hex(manifest.dump());  // compact; nlohmann's objects keep their keys sorted
}
}  // namespace

std::string manifestContentHash(std::string_view text, const std::string& name) {
  json manifest;
  try {
    manifest = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError({name}, std::string("not valid JSON: ") + e.what());
  }
  if (!manifest.is_object()) throw InputError({name}, "expected a JSON object (a fala manifest)");
  return contentHash(std::move(manifest));
}

std::string sealManifest(std::string_view text) {
  json manifest = json::parse(text);
  manifest[kSelfHashKey] = contentHash(manifest);
  return manifest.dump(2) + "\n";
}

void writeManifest(const std::filesystem::path& dir, const std::string& text) {
  json manifest = json::parse(text);
  auto& files = manifest["files"];
  std::sort(files.begin(), files.end(),
            [](const json& a, const json& b) { return a.at("order") < b.at("order"); });
  const std::string sorted = sealManifest(manifest.dump());
  writeFileAtomic(dir / "manifest.json", sorted);
  writeFileAtomic(dir / "manifest.csv", manifestCsv(sorted));
}

}  // namespace fala::stimuli
