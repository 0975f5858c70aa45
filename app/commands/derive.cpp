// `fala derive <dir> -o model.toml`: visemes from measured motion (§IV, docs/derive.md).
#include "fala/derive/derive.h"

#include <cstdio>

#include "fala/core/error.h"
#include "fala/core/files.h"

#include "commands/registry.h"

namespace fala::cli {
namespace {

struct Options {
  std::string dir;
  std::string output;
  std::string report;
  std::string kRange = "1:6";
  std::string rest;
  std::string base = "cdv";
  int restarts = 40;
  uint64_t seed = 1;
  double maxGap_ms = 50;
  double smoothing_ms = 20;
};

std::pair<double, double> parsePair(const std::string& text, char sep, const std::string& option) {
  const size_t at = text.find(sep);
  try {
    if (at == std::string::npos) throw std::invalid_argument("no separator");
    size_t used = 0;
    const double a = std::stod(text.substr(0, at), &used);
    if (used != at) throw std::invalid_argument("trailing");
    const std::string rest = text.substr(at + 1);
    const double b = std::stod(rest, &used);
    if (used != rest.size()) throw std::invalid_argument("trailing");
    return {a, b};
  } catch (const std::exception&) {
    throw InputError({"", 0, option}, "expected A" + std::string(1, sep) + "B, got '" + text + "'");
  }
}

void run(const Options& o) {
  derive::DeriveOptions d;
  const auto [kMin, kMax] = parsePair(o.kRange, ':', "--k-range");
  if (kMin < 1 || kMax < kMin || kMin != static_cast<int>(kMin) || kMax != static_cast<int>(kMax))
    throw InputError({"", 0, "--k-range"}, "expected whole numbers 1 <= a <= b, got '" + o.kRange + "'");
  d.kMin = static_cast<int>(kMin);
  d.kMax = static_cast<int>(kMax);
  if (o.restarts < 1) throw InputError({"", 0, "--restarts"}, "expected at least 1 run per K");
  d.restarts = o.restarts;
  d.seed = o.seed;
  d.baseModel = o.base;
  if (!(o.maxGap_ms >= 0)) throw InputError({"", 0, "--max-gap-ms"}, "expected a duration >= 0 ms");
  d.tracks.maxInterpolatedGap_s = o.maxGap_ms / 1000;
  if (!(o.smoothing_ms > 0)) throw InputError({"", 0, "--smoothing-ms"}, "expected a half-width > 0 ms");
  d.smoothing_s = o.smoothing_ms / 1000;
  if (!o.rest.empty()) {
    d.rest = parsePair(o.rest, ',', "--rest");
    if (!(d.rest->second > d.rest->first))
      throw InputError({"", 0, "--rest"}, "expected START,END in seconds with END > START");
  }
  const derive::DeriveResult r = derive::deriveFolder(o.dir, d);
  const std::filesystem::path out(o.output);
  const std::string name = out.stem().string();
  const std::string toml = derive::modelToml(r, name);
  visemes::VisemeModel::parse(toml, out);  // what is written loads with --model
  writeFileAtomic(out, toml);
  std::filesystem::path tmj = out;
  tmj.replace_extension(".tmj.json");
  writeFileAtomic(tmj, derive::tmjJson(r));
  if (!o.report.empty()) derive::writeReport(r, o.report);
  size_t used = 0;
  for (const auto& t : r.tokens) used += t.excluded.empty();
  std::printf("%zu recordings, %zu tokens (%zu used)\n", r.recordings.size(), r.tokens.size(), used);
  for (const auto& g : r.groups) {
    if (g.visemes.empty()) continue;
    std::printf("  %-4s K=%d:", g.group.c_str(), g.search.chosen.k);
    for (const auto& v : g.visemes) std::printf(" %s(%zu)", v.name.c_str(), v.contexts.size());
    std::printf("\n");
  }
  std::printf("TMJ centre from P4 at rest: (%.1f, %.1f, %.1f) mm, radius %.1f mm, residual %.2f mm%s\n",
              r.tmj.centreFromP4_mm.x, r.tmj.centreFromP4_mm.y, r.tmj.centreFromP4_mm.z, r.tmj.radius_mm,
              r.tmj.residualRms_mm, r.tmj.ok ? "" : " (not determined)");
  std::printf("wrote %s and %s\n", out.string().c_str(), tmj.string().c_str());
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "derive",
      "Derive a viseme model from measured fiducial tracks (§IV; docs/derive.md). Reads every\n"
      "<name>.csv (fala tracks: t_s, P1_x..P4_z mm, optional R1_x..Rn_z head markers; or an OpenFace\n"
      "2.x landmark CSV) with its <name>.TextGrid (or .lab, .txt) in <dir>; writes a model file that\n"
      "--model loads, <model>.tmj.json (the TMJ centre for a head's landmarks) and, with --report,\n"
      "derive.json and PNG/SVG figures.");
  cmd->add_option("dir", o->dir, "Folder of tracks and transcriptions")->required();
  cmd->add_option("-o,--output", o->output, "The model file to write (.toml)")->required();
  cmd->add_option("--report", o->report, "Folder for derive.json and the figures");
  cmd->add_option("--restarts", o->restarts, "K-means runs per K (§IV: 40)")->capture_default_str();
  cmd->add_option("--k-range", o->kRange, "K tried per homophene group, a:b (1 allows a single viseme)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the K-means starts")->capture_default_str();
  cmd->add_option("--base", o->base, "Model whose groups, contexts and rules are kept: cdv, civ or a file")
      ->capture_default_str();
  cmd->add_option("--rest", o->rest,
                  "Rest interval START,END in s (default: each recording's leading pause)");
  cmd->add_option("--max-gap-ms", o->maxGap_ms,
                  "Missing runs up to this long are interpolated, longer ones excluded")
      ->capture_default_str();
  cmd->add_option("--smoothing-ms", o->smoothing_ms,
                  "Half-width of the Savitzky-Golay fits of position and velocity")
      ->capture_default_str();
  cmd->callback([o] { run(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
