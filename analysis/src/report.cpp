#include "fala/analysis/report.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "fala/analysis/csv.h"
#include "fala/core/files.h"
#include "fala/core/version.h"

namespace fala::analysis {

namespace {

using nlohmann::json;

std::string num(double v) {
  if (!std::isfinite(v)) return "NA";
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

json jnum(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
json jopt(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}

std::string percentCorrectCsv(const Tables& t) {
  std::string out = csvLine({"condition", "snr_db", "n", "correct", "percent", "wilson_lo", "wilson_hi",
                             "boot_lo", "boot_hi", "rau", "subjects"});
  for (const auto& r : t.percent_correct)
    out += csvLine({r.condition, num(r.snr_db), std::to_string(r.count.n), std::to_string(r.count.correct),
                    num(r.percent), num(r.wilson.lo), num(r.wilson.hi), num(r.bootstrap.lo),
                    num(r.bootstrap.hi), num(r.rau), std::to_string(r.subjects)});
  return out;
}

std::string perSubjectCsv(const Tables& t) {
  std::string out = csvLine({"subject", "condition", "snr_db", "n", "correct", "percent", "rau"});
  for (const auto& r : t.per_subject)
    out += csvLine({r.subject, r.condition, num(r.snr_db), std::to_string(r.count.n),
                    std::to_string(r.count.correct), num(r.percent), num(r.rau)});
  return out;
}

std::string perItemCsv(const Tables& t) {
  std::string out = csvLine({"item", "condition", "snr_db", "n", "correct", "percent"});
  for (const auto& r : t.per_item)
    out += csvLine({r.item, r.condition, num(r.snr_db), std::to_string(r.count.n),
                    std::to_string(r.count.correct), num(r.percent)});
  return out;
}

std::string optNum(const std::optional<double>& v) {
  return v ? num(*v) : "NA";
}

std::string gainsCsv(const Tables& t) {
  std::string out = csvLine(
      {"condition", "reference", "snr_db", "gain_pp", "relative_gain", "share_of_real_video", "rau_gain"});
  for (const auto& g : t.gains)
    out += csvLine({g.condition, g.reference, num(g.snr_db), num(g.gain_pp), optNum(g.relative_gain),
                    optNum(g.share_of_real_video), num(g.rau_gain)});
  return out;
}

std::string pairedCsv(const PairedTests& p) {
  std::string out = csvLine({"snr_db", "condition", "reference", "test", "statistic", "df", "n", "p",
                             "p_holm", "method", "supplementary", "note"});
  for (const auto& e : p.entries)
    out += csvLine({num(e.snr_db), e.condition, e.reference, e.test, num(e.result.statistic),
                    optNum(e.result.df), std::to_string(e.result.n), optNum(e.result.p), optNum(e.p_holm),
                    e.result.method, e.supplementary ? "1" : "0", e.note});
  return out;
}

json tablesJson(const Tables& t) {
  json pc = json::array();
  for (const auto& r : t.percent_correct)
    pc.push_back({{"condition", r.condition},
                  {"snr_db", r.snr_db},
                  {"n", r.count.n},
                  {"correct", r.count.correct},
                  {"percent", jnum(r.percent)},
                  {"wilson_ci", {jnum(r.wilson.lo), jnum(r.wilson.hi)}},
                  {"bootstrap_ci", {jnum(r.bootstrap.lo), jnum(r.bootstrap.hi)}},
                  {"rau", jnum(r.rau)},
                  {"subjects", r.subjects}});
  json gains = json::array();
  for (const auto& g : t.gains)
    gains.push_back({{"condition", g.condition},
                     {"reference", g.reference},
                     {"snr_db", g.snr_db},
                     {"gain_pp", g.gain_pp},
                     {"relative_gain", jopt(g.relative_gain)},
                     {"share_of_real_video", jopt(g.share_of_real_video)},
                     {"rau_gain", g.rau_gain}});
  return {{"percent_correct", pc}, {"gains", gains}};
}

json pairedJson(const PairedTests& p) {
  json a = json::array();
  for (const auto& e : p.entries)
    a.push_back({{"snr_db", e.snr_db},
                 {"condition", e.condition},
                 {"reference", e.reference},
                 {"test", e.test},
                 {"statistic", jnum(e.result.statistic)},
                 {"df", jopt(e.result.df)},
                 {"n", e.result.n},
                 {"p", jopt(e.result.p)},
                 {"p_holm", jopt(e.p_holm)},
                 {"method", e.result.method},
                 {"supplementary", e.supplementary},
                 {"note", e.note}});
  return a;
}

}  // namespace

Analysis runAnalysis(const TrialSet& trials, const AnalysisOptions& options) {
  Analysis a;
  a.source = trials.source;
  a.options = options;
  a.design = buildDesign(trials, options.reference);
  TableOptions to;
  to.bootstrap_resamples = options.bootstrap_resamples;
  to.seed = options.seed;
  to.real_video = options.real_video;
  a.tables = computeTables(a.design, to);
  for (const auto& n : a.tables.notes) a.skipped.push_back(n);
  if (options.tables_only) {
    a.skipped.push_back("significance tests, GLMM, psychometric fits, confusions: tables-only run");
    return a;
  }
  a.paired = runPairedTests(a.design);
  for (const auto& n : a.paired.notes) a.skipped.push_back(n);
  return a;
}

std::string resultsJson(const Analysis& a) {
  const Design& d = a.design;
  json j;
  j["fala_version"] = versionLine();
  j["source"] = a.source;
  j["reference"] = d.conditions.front();
  j["conditions"] = d.conditions;
  j["snrs_db"] = d.snrs_db;
  j["subjects"] = d.subjects.size();
  j["items"] = d.items.size();
  j["trials"] = d.trials();
  j["seed"] = a.options.seed;
  j["bootstrap_resamples"] = a.options.bootstrap_resamples;
  j["real_video"] = a.options.real_video;
  const json t = tablesJson(a.tables);
  j["percent_correct"] = t["percent_correct"];
  j["gains"] = t["gains"];
  if (!a.options.tables_only) j["paired_tests"] = pairedJson(a.paired);
  j["skipped"] = a.skipped;
  return j.dump(2) + "\n";
}

void writeReport(const Analysis& a, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  writeFileAtomic(dir / "percent_correct.csv", percentCorrectCsv(a.tables));
  writeFileAtomic(dir / "per_subject.csv", perSubjectCsv(a.tables));
  writeFileAtomic(dir / "per_item.csv", perItemCsv(a.tables));
  writeFileAtomic(dir / "gains.csv", gainsCsv(a.tables));
  if (!a.options.tables_only) writeFileAtomic(dir / "paired_tests.csv", pairedCsv(a.paired));
  writeFileAtomic(dir / "results.json", resultsJson(a));
}

}  // namespace fala::analysis
