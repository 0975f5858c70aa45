// The self-contained HTML report: a results section with the plots inlined
// as base64 PNG, the main tables and what was skipped.
#include "report_html.h"

#include <cmath>
#include <cstdio>

#include "fala/core/files.h"
#include "fala/core/version.h"

namespace fala::analysis {

namespace {

std::string base64(std::string_view bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned a = static_cast<unsigned char>(bytes[i]);
    const unsigned b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const unsigned c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const unsigned v = (a << 16) | (b << 8) | c;
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? abc[v & 63] : '=';
  }
  return out;
}

std::string esc(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string f(double v, const char* format = "%.1f") {
  if (!std::isfinite(v)) return "–";
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string pText(std::optional<double> p) {
  if (!p) return "–";
  if (*p < 1e-4) return f(*p, "%.1e");
  return f(*p, "%.4f");
}

std::string figure(const PlotFile& plot) {
  for (const auto& file : plot.files)
    if (file.extension() == ".png")
      return "<figure><img alt=\"" + esc(plot.title) + "\" src=\"data:image/png;base64," +
             base64(readFile(file)) + "\"><figcaption>" + esc(plot.title) + "</figcaption></figure>\n";
  return "";
}

std::string percentTable(const Analysis& a) {
  std::string h =
      "<table><tr><th>condition</th><th>SNR (dB)</th><th>n</th><th>correct</th><th>%</th>"
      "<th>Wilson 95% CI</th><th>bootstrap 95% CI</th><th>RAU</th></tr>\n";
  for (const auto& r : a.tables.percent_correct)
    h += "<tr><td>" + esc(r.condition) + "</td><td>" + f(r.snr_db, "%g") + "</td><td>" +
         std::to_string(r.count.n) + "</td><td>" + std::to_string(r.count.correct) + "</td><td>" +
         f(r.percent) + "</td><td>" + f(r.wilson.lo) + "–" + f(r.wilson.hi) + "</td><td>" +
         f(r.bootstrap.lo) + "–" + f(r.bootstrap.hi) + "</td><td>" + f(r.rau) + "</td></tr>\n";
  return h + "</table>\n";
}

std::string gainsAndTests(const Analysis& a) {
  std::string h =
      "<table><tr><th>condition</th><th>SNR (dB)</th><th>gain (pp)</th><th>relative gain</th>"
      "<th>share of real video</th><th>Wilcoxon V</th><th>p (Holm)</th><th>t on RAU</th>"
      "<th>p (Holm)</th></tr>\n";
  for (const auto& g : a.tables.gains) {
    std::string w = "–", wp = "–", t = "–", tp = "–";
    for (const auto& e : a.paired.entries) {
      if (e.condition != g.condition || e.snr_db != g.snr_db) continue;
      if (e.test == kWilcoxon) w = f(e.result.statistic, "%g"), wp = pText(e.p_holm);
      if (e.test == kTTestRau) t = f(e.result.statistic, "%.2f"), tp = pText(e.p_holm);
    }
    h += "<tr><td>" + esc(g.condition) + "</td><td>" + f(g.snr_db, "%g") + "</td><td>" +
         f(g.gain_pp, "%+.1f") + "</td><td>" + (g.relative_gain ? f(*g.relative_gain, "%.2f") : "–") +
         "</td><td>" + (g.share_of_real_video ? f(*g.share_of_real_video, "%.2f") : "–") + "</td><td>" + w +
         "</td><td>" + wp + "</td><td>" + t + "</td><td>" + tp + "</td></tr>\n";
  }
  return h + "</table>\n";
}

std::string glmmTable(const GlmmAnalysis& g) {
  std::string h = "<table><tr><th>term</th><th>estimate</th><th>SE</th><th>z</th><th>p</th></tr>\n";
  for (const auto& e : g.linear.fixed_effects)
    h += "<tr><td>" + esc(e.term) + "</td><td>" + f(e.estimate, "%.3f") + "</td><td>" + f(e.se, "%.3f") +
         "</td><td>" + f(e.z, "%.2f") + "</td><td>" + pText(e.p) + "</td></tr>\n";
  h += "</table>\n<p>Random-effect SDs: subject " + f(g.linear.sd_subject, "%.3f") + ", item " +
       f(g.linear.sd_item, "%.3f") + "; −2 log L = " + f(g.linear.minus2loglik, "%.2f") +
       ", AIC = " + f(g.linear.aic, "%.2f") + "; SEs from the " + esc(g.linear.se_method) +
       ". Interaction condition × SNR: χ²(" + std::to_string(g.interaction.df) +
       ") = " + f(g.interaction.chisq, "%.2f") + ", p = " + pText(g.interaction.p) + ".</p>\n";
  return h;
}

std::string psychometricTable(const Analysis& a) {
  std::string h =
      "<table><tr><th>condition</th><th>threshold (dB)</th><th>95% CI</th><th>slope (1/dB)</th>"
      "<th>guess γ</th><th>lapse λ</th><th>benefit (dB)</th><th>95% CI</th></tr>\n";
  for (const auto& p : a.psychometric)
    h += "<tr><td>" + esc(p.condition) + "</td><td>" + f(p.params.threshold_db) + "</td><td>" +
         f(p.threshold_lo) + "–" + f(p.threshold_hi) + "</td><td>" + f(p.params.slope_per_db, "%.3f") +
         "</td><td>" + f(p.params.guess, "%.3f") + (p.guess_fixed ? " (fixed)" : "") + "</td><td>" +
         f(p.params.lapse, "%.3f") + "</td><td>" + (p.benefit_db ? f(*p.benefit_db) : "–") + "</td><td>" +
         (p.benefit_db ? f(p.benefit_lo) + "–" + f(p.benefit_hi) : "–") + "</td></tr>\n";
  return h + "</table>\n";
}

}  // namespace

std::string reportHtml(const Analysis& a, const std::vector<PlotFile>& plots) {
  const Design& d = a.design;
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Intelligibility "
      "results</title>\n"
      "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}"
      "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:2px "
      "6px;text-align:right}"
      "img{max-width:100%}figcaption{font-size:90%;color:#444}</style></head><body>\n";
  h += "<h1>Results</h1>\n<p>" + std::to_string(d.subjects.size()) + " subjects, " +
       std::to_string(d.items.size()) + " items, " + std::to_string(d.conditions.size()) + " conditions, " +
       std::to_string(d.snrs_db.size()) + " SNRs: " + std::to_string(d.trials()) + " trials from " +
       esc(a.source) + ". Reference condition: " +
       (a.reference_present ? esc(d.conditions.front()) + " (" + esc(a.reference_from) + ")"
                            : "absent (\"" + esc(a.options.reference) + "\" is not in the data)") +
       ". Bootstrap: " + std::to_string(a.options.bootstrap_resamples) + " subject-cluster resamples, seed " +
       std::to_string(a.options.seed) + ". " + esc(versionLine()) + ".</p>\n";
  h += "<h2>Intelligibility against SNR</h2>\n";
  for (const auto& p : plots)
    if (p.name == "fig14_percent_correct") h += figure(p);
  h += percentTable(a);
  h += "<h2>Gains over the reference and their significance</h2>\n<p>Gains in percentage points; relative "
       "gain "
       "(Sumby &amp; Pollack 1954) (P − P<sub>ref</sub>)/(1 − P<sub>ref</sub>); Wilcoxon signed-rank test on "
       "per-subject counts and paired t test on RAU (Studebaker 1985), Holm (1979) adjusted across SNRs and "
       "conditions.</p>\n";
  for (const auto& p : plots)
    if (p.name == "gains") h += figure(p);
  h += gainsAndTests(a);
  if (a.glmm) {
    h += "<h2>Mixed-effects logistic regression</h2>\n<p>correct ~ condition × snr_c + (1|subject) + "
         "(1|item), "
         "snr_c = (SNR + 12 dB)/6 dB; Laplace approximation as lme4 (Bates et al. 2015).</p>\n";
    h += glmmTable(*a.glmm);
  }
  if (!a.psychometric.empty()) {
    h += "<h2>Psychometric functions</h2>\n";
    for (const auto& p : plots)
      if (p.name == "psychometric") h += figure(p);
    h += psychometricTable(a);
  }
  if (a.confusions) {
    h += "<h2>Confusions</h2>\n<p>Row-normalised confusion matrices at the lowest SNR; all matrices are in "
         "confusions.csv and the information transmitted (Miller &amp; Nicely 1955) in "
         "information_transfer.csv.</p>\n";
    for (const auto& p : plots)
      if (p.name.find("confusion_") == 0 &&
          p.name.find("_" + f(d.snrs_db.front(), "%g") + "dB") != std::string::npos)
        h += figure(p);
  }
  if (!a.skipped.empty()) {
    h += "<h2>Notes: skipped or flagged</h2>\n<ul>\n";
    for (const auto& s : a.skipped) h += "<li>" + esc(s) + "</li>\n";
    h += "</ul>\n";
  }
  return h + "</body></html>\n";
}

}  // namespace fala::analysis
