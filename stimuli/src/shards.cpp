#include "fala/stimuli/shards.h"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/stimuli/manifest.h"

namespace fala::stimuli {
namespace fs = std::filesystem;

Shard parseShard(const std::string& text) {
  Shard s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.k >> slash >> s.n) || slash != '/' || !in.eof() || s.n < 1 || s.k < 1 || s.k > s.n)
    throw InputError({"", 0, "--shard"}, "expected K/N with 1 <= K <= N, e.g. 2/8; got '" + text + "'");
  return s;
}

std::vector<WorkUnit> allUnits(const Protocol& p) {
  std::vector<WorkUnit> units;
  for (size_t i = 0; i < p.items.size(); ++i) {
    units.push_back({i, std::nullopt});
    for (size_t c = 0; c < p.conditions.size(); ++c)
      if (p.conditions[c].kind != ConditionKind::AudioOnly) units.push_back({i, c});
  }
  return units;
}

std::vector<WorkUnit> shardUnits(const Protocol& p, const Shard& shard) {
  std::vector<WorkUnit> units;
  const std::vector<WorkUnit> every = allUnits(p);
  for (size_t u = 0; u < every.size(); ++u)
    if (static_cast<int>(u % static_cast<size_t>(shard.n)) == shard.k - 1) units.push_back(every[u]);
  return units;
}

fs::path shardManifestPath(const fs::path& dir, const Shard& shard) {
  return dir / ("manifest.shard-" + std::to_string(shard.k) + "-of-" + std::to_string(shard.n) + ".json");
}

MergeResult mergeShardManifests(const fs::path& dir, int n) {
  MergeResult result;
  for (int k = 1; k <= n; ++k)
    if (!fs::exists(shardManifestPath(dir, {k, n}))) result.missing.push_back({k, n});
  if (!result.missing.empty()) return result;
  nlohmann::json merged;
  for (int k = 1; k <= n; ++k) {
    const fs::path path = shardManifestPath(dir, {k, n});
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
  writeManifest(dir, merged.dump(2) + "\n");
  result.merged = true;
  return result;
}

int shardCountIn(const fs::path& dir) {
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      int k = 0, n = 0;
      if (std::sscanf(e.path().filename().string().c_str(), "manifest.shard-%d-of-%d.json", &k, &n) == 2)
        return n;
    }
  throw InputError({dir.string(), 0, ""}, "no shard manifests (manifest.shard-K-of-N.json) in this folder");
}

}  // namespace fala::stimuli
