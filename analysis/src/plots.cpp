#include "fala/analysis/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <plstream.h>

#include "fala/analysis/logatomes.h"
#include "fala/analysis/report.h"
#include "fala/core/error.h"
#include "fala/core/files.h"

namespace fala::analysis {

namespace {

namespace fs = std::filesystem;

// Colour map 0: 0 background white, 1 axes black, 2 grid, 3 reference lines, 4–11 the conditions,
// 12 the heatmap's fill (set per cell).
constexpr int kGrid = 2, kReferenceLine = 3, kFirstCondition = 4, kConditionColours = 8, kFill = 12;
// Okabe & Ito (2008), colour-blind safe; the reference (first condition) black.
constexpr int kConditionRgb[kConditionColours][3] = {{0, 0, 0},      {230, 159, 0}, {0, 114, 178},
                                                     {0, 158, 115},  {213, 94, 0},  {204, 121, 167},
                                                     {86, 180, 233}, {240, 228, 66}};
// Filled and open shapes that differ in a greyscale print too.
const char* const kMarkers[kConditionColours] = {"●", "▲", "■", "◆", "▼", "○", "△", "□"};
constexpr int kLineStyles[kConditionColours] = {1, 2, 3, 4, 5, 6, 7, 8};

struct Series {
  std::string name;
  std::vector<double> x, y, lo, hi;  ///< lo/hi empty: no error bars
  bool points = true, line = true;
  int condition = 0;               ///< its index in the design's conditions: colour, marker, line style
  double dx = 0.0;                 ///< horizontal dodge of points and error bars (dB), so bars do not overlap
  std::vector<std::string> marks;  ///< per point: a significance mark drawn above it ("" none)
};

struct Chart {
  std::string title, xlabel, ylabel;
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  std::vector<Series> series;
  std::vector<double> hline;      ///< horizontal reference lines
  std::vector<std::string> note;  ///< lines under the plot (what the marks mean)
};

std::unique_ptr<plstream> openStream(const char* device, const fs::path& file, int w, int h) {
  auto pls = std::make_unique<plstream>();
  pls->sdev(device);
  pls->sfnam(file.c_str());
  pls->spage(0, 0, w, h, 0, 0);
  PLINT r[13], g[13], b[13];
  const int fixed[4][3] = {{255, 255, 255}, {0, 0, 0}, {200, 200, 200}, {128, 128, 128}};
  for (int i = 0; i < 4; ++i) r[i] = fixed[i][0], g[i] = fixed[i][1], b[i] = fixed[i][2];
  for (int i = 0; i < kConditionColours; ++i)
    r[kFirstCondition + i] = kConditionRgb[i][0], g[kFirstCondition + i] = kConditionRgb[i][1],
                        b[kFirstCondition + i] = kConditionRgb[i][2];
  r[kFill] = g[kFill] = b[kFill] = 255;
  pls->scmap0(r, g, b, 13);
  pls->init();
  return pls;
}

PLINT colourOf(int condition) {
  return kFirstCondition + condition % kConditionColours;
}

void drawChart(plstream& pls, const Chart& c) {
  pls.adv(0);
  pls.vpor(0.1, 0.95, c.note.empty() ? 0.12 : 0.19, 0.9);
  pls.wind(c.xmin, c.xmax, c.ymin, c.ymax);
  pls.col0(kGrid);
  pls.lsty(2);
  pls.box("g", 0, 0, "g", 0, 0);
  pls.lsty(1);
  pls.col0(1);
  pls.width(1.0);
  pls.box("bcnst", 0, 0, "bcnstv", 0, 0);
  pls.lab(c.xlabel.c_str(), c.ylabel.c_str(), c.title.c_str());
  pls.schr(0, 0.75);
  for (size_t i = 0; i < c.note.size(); ++i)
    pls.mtex("b", 5.6 + 1.4 * static_cast<double>(i), 0.0, 0.0, c.note[i].c_str());
  pls.schr(0, 1.0);
  for (double y : c.hline) {
    const PLFLT xs[2] = {c.xmin, c.xmax}, ys[2] = {y, y};
    pls.col0(kReferenceLine);
    pls.line(2, xs, ys);
  }
  std::vector<PLINT> opts, colors, lstyles, symbolColors, symbolNumbers;
  std::vector<PLFLT> widths, scales;
  std::vector<const char*> texts, symbols;
  const double markUp = 0.03 * (c.ymax - c.ymin);
  for (const Series& s : c.series) {
    const ConditionStyle style = conditionStyle(static_cast<size_t>(s.condition));
    const PLINT col = colourOf(s.condition);
    pls.col0(col);
    pls.width(2.0);
    const PLINT n = static_cast<PLINT>(s.x.size());
    std::vector<PLFLT> xd = s.x;
    for (double& x : xd) x += s.dx;
    if (s.line) {
      pls.lsty(style.line_style);
      pls.line(n, xd.data(), s.y.data());
      pls.lsty(1);
    }
    pls.width(1.5);
    if (!s.lo.empty()) pls.erry(n, xd.data(), s.lo.data(), s.hi.data());
    pls.schr(0, 1.1);
    if (s.points) pls.string(n, xd.data(), s.y.data(), style.marker.c_str());
    for (size_t i = 0; i < s.marks.size() && i < s.x.size(); ++i)
      if (!s.marks[i].empty()) {
        const double top = s.hi.empty() ? s.y[i] : std::max(s.y[i], s.hi[i]);
        pls.ptex(xd[i], top + markUp, 1, 0, 0.5, s.marks[i].c_str());
      }
    pls.schr(0, 1.0);
    opts.push_back((s.line ? PL_LEGEND_LINE : 0) | (s.points ? PL_LEGEND_SYMBOL : 0));
    colors.push_back(col), lstyles.push_back(s.line ? style.line_style : 1), widths.push_back(2.0),
        symbolColors.push_back(col);
    scales.push_back(1.0), symbolNumbers.push_back(1), texts.push_back(s.name.c_str()),
        symbols.push_back(kMarkers[static_cast<size_t>(s.condition) % kConditionColours]);
  }
  pls.width(1.0);
  pls.col0(1);
  PLFLT lw, lh;
  std::vector<PLINT> textColors(c.series.size(), 1);
  pls.legend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_LEFT | PL_POSITION_TOP,
             0.02, 0.02, 0.08, 0, 1, 1, 0, 0, static_cast<PLINT>(c.series.size()), opts.data(), 1.0, 1.0, 2.0,
             0.0, textColors.data(), texts.data(), nullptr, nullptr, nullptr, nullptr, colors.data(),
             lstyles.data(), widths.data(), symbolColors.data(), scales.data(), symbolNumbers.data(),
             symbols.data());
}

// Draws into a temporary file per device, then renames it into place.
PlotFile renderChart(const Chart& c, const fs::path& dir, const std::string& name, bool svg = true) {
  PlotFile out{name, c.title, {}};
  std::vector<std::pair<const char*, const char*>> devices = {{"pngcairo", ".png"}};
  if (svg) devices.emplace_back("svgcairo", ".svg");
  for (const auto& [device, ext] : devices) {
    AtomicOutput file(dir / (name + ext));
    {
      auto pls = openStream(device, file.tempPath(), 800, 560);
      drawChart(*pls, c);
    }  // the stream's destructor finishes the file
    file.commit();
    out.files.push_back(file.target());
  }
  return out;
}

// Horizontal dodge of condition k of n (dB): the conditions' points and bars side by side.
double dodge(size_t k, size_t n, double step) {
  return (static_cast<double>(k) - (static_cast<double>(n) - 1) / 2.0) * step;
}

// The step between dodged conditions: a tenth of the smallest SNR spacing, at most 0.5 dB.
double dodgeStep(const std::vector<double>& snrs) {
  double gap = 6.0;
  for (size_t i = 1; i < snrs.size(); ++i) gap = std::min(gap, snrs[i] - snrs[i - 1]);
  return std::min(0.5, gap / 10.0);
}

// "*" p < 0.05, "**" p < 0.01, "***" p < 0.001 of the Holm-adjusted Wilcoxon test at this SNR.
std::string significanceMark(const Analysis& a, const std::string& condition, double snr) {
  for (const auto& e : a.paired.entries)
    if (e.test == kWilcoxon && e.condition == condition && e.snr_db == snr && e.p_holm)
      return *e.p_holm < 0.001 ? "***" : *e.p_holm < 0.01 ? "**" : *e.p_holm < 0.05 ? "*" : "";
  return "";
}

// What the significance marks of a chart mean; says so when none is drawn.
std::vector<std::string> marksNote(const Chart& c, const std::string& reference) {
  bool any = false;
  for (const Series& s : c.series)
    for (const std::string& m : s.marks) any = any || !m.empty();
  return {"* p < 0.05, ** p < 0.01, *** p < 0.001 against " + reference +
              (any ? "" : " (no mark: none below 0.05)"),
          "Wilcoxon signed-rank test on per-subject counts, Holm-corrected across SNRs and conditions"};
}

}  // namespace

ConditionStyle conditionStyle(size_t k) {
  const size_t i = k % kConditionColours;
  return {{kConditionRgb[i][0], kConditionRgb[i][1], kConditionRgb[i][2]}, kMarkers[i], kLineStyles[i]};
}

const HeatmapLayout& heatmapLayout() {
  static const HeatmapLayout layout;
  return layout;
}

std::array<int, 3> heatmapColour(double v) {
  v = std::clamp(v, 0.0, 1.0);
  constexpr int dark[3] = {13, 51, 128};
  std::array<int, 3> rgb{};
  for (int c = 0; c < 3; ++c) rgb[c] = static_cast<int>(std::lround(255.0 + v * (dark[c] - 255.0)));
  return rgb;
}

std::array<int, 2> heatmapCellCentrePx(int i, int j, int rows, int columns) {
  const HeatmapLayout& l = heatmapLayout();
  const double x = l.left + (l.right - l.left) * (j + 0.5) / columns;
  const double y = l.bottom + (l.top - l.bottom) * (rows - 1 - i + 0.5) / rows;
  return {static_cast<int>(std::floor(x * l.width_px)),
          static_cast<int>(std::floor((1.0 - y) * l.height_px))};
}

namespace {

Chart fig14(const Analysis& a) {
  const Design& d = a.design;
  Chart c{"Percentage of correct responses (cf. Fig. 14), Wilson 95% CI", "SNR (dB)", "correct (%)"};
  c.xmin = d.snrs_db.front() - 2, c.xmax = d.snrs_db.back() + 2, c.ymin = 0, c.ymax = 100;
  const double step = dodgeStep(d.snrs_db);
  for (size_t k = 0; k < d.conditions.size(); ++k) {
    Series s{d.conditions[k]};
    s.condition = static_cast<int>(k);
    s.dx = dodge(k, d.conditions.size(), step);
    for (const auto& r : a.tables.percent_correct)
      if (r.condition == d.conditions[k] && r.count.n > 0) {
        s.x.push_back(r.snr_db), s.y.push_back(r.percent), s.lo.push_back(r.wilson.lo),
            s.hi.push_back(r.wilson.hi);
        s.marks.push_back(k == 0 ? "" : significanceMark(a, d.conditions[k], r.snr_db));
      }
    c.series.push_back(s);
  }
  c.hline = {100.0 * a.options.chance.value_or(kChance28)};  // chance: 1/28 with 27 logatomes + "none"
  if (a.reference_present && d.conditions.size() > 1) c.note = marksNote(c, d.conditions.front());
  return c;
}

Chart gainsChart(const Analysis& a) {
  const Design& d = a.design;
  Chart c{"Gain over " + d.conditions.front() + " (percentage points), subject-bootstrap 95% CI", "SNR (dB)",
          "gain (pp)"};
  c.xmin = d.snrs_db.front() - 2, c.xmax = d.snrs_db.back() + 2;
  double lo = 0, hi = 10;
  const double step = dodgeStep(d.snrs_db);
  for (size_t k = 1; k < d.conditions.size(); ++k) {
    Series s{d.conditions[k]};
    s.condition = static_cast<int>(k);
    s.dx = dodge(k - 1, d.conditions.size() - 1, step);
    for (const auto& g : a.tables.gains)
      if (g.condition == d.conditions[k]) {
        s.x.push_back(g.snr_db), s.y.push_back(g.gain_pp);
        const bool ci = std::isfinite(g.bootstrap.lo) && std::isfinite(g.bootstrap.hi);
        s.lo.push_back(ci ? g.bootstrap.lo : g.gain_pp), s.hi.push_back(ci ? g.bootstrap.hi : g.gain_pp);
        s.marks.push_back(significanceMark(a, d.conditions[k], g.snr_db));
      }
    for (size_t i = 0; i < s.y.size(); ++i) lo = std::min(lo, s.lo[i]), hi = std::max(hi, s.hi[i]);
    c.series.push_back(s);
  }
  c.ymin = std::floor(lo / 10) * 10 - 5, c.ymax = std::ceil(hi / 10) * 10 + 10;
  c.hline = {0.0};
  c.note = marksNote(c, d.conditions.front());
  return c;
}

Chart psychometricChart(const Analysis& a) {
  const Design& d = a.design;
  char title[120];
  std::snprintf(title, sizeof title,
                "Psychometric functions (maximum likelihood); grey line: %g%% (SRT level)",
                a.options.srt_percent);
  Chart c{title, "SNR (dB)", "correct (%)"};
  c.xmin = d.snrs_db.front() - 6, c.xmax = d.snrs_db.back() + 6, c.ymin = 0, c.ymax = 100;
  for (const auto& f : a.psychometric) {
    const auto it = std::find(d.conditions.begin(), d.conditions.end(), f.condition);
    const int k = static_cast<int>(it - d.conditions.begin());
    Series curve{f.condition + " fit"}, pts{f.condition};
    curve.points = false;
    curve.condition = pts.condition = k;
    for (int i = 0; i <= 200; ++i) {
      const double x = c.xmin + (c.xmax - c.xmin) * i / 200.0;
      curve.x.push_back(x), curve.y.push_back(100 * psychometric(f.params, x));
    }
    pts.line = false;
    for (const auto& p : f.data) pts.x.push_back(p.snr_db), pts.y.push_back(100.0 * p.correct / p.n);
    c.series.push_back(curve);
    c.series.push_back(pts);
  }
  c.hline = {a.options.srt_percent};
  return c;
}

}  // namespace

PlotFile writeHeatmap(const ConfusionMatrix& m, const fs::path& dir) {
  char name[96];
  std::snprintf(name, sizeof name, "confusion_%s_%gdB", m.condition.c_str(), m.snr_db);
  char title[160];
  std::snprintf(title, sizeof title, "Confusions, %s at %g dB (row proportions: white 0, dark blue 1)",
                m.condition.c_str(), m.snr_db);
  PlotFile out{name, title, {}};
  const int rows = static_cast<int>(m.stimuli.size()), cols = static_cast<int>(m.responses.size());
  const HeatmapLayout& l = heatmapLayout();
  for (const auto& [device, ext] : {std::pair{"pngcairo", ".png"}, std::pair{"svgcairo", ".svg"}}) {
    AtomicOutput file(dir / (std::string(name) + ext));
    {
      auto pls = openStream(device, file.tempPath(), l.width_px, l.height_px);
      pls->adv(0);
      pls->vpor(l.left, l.right, l.bottom, l.top);
      // World coordinates: one unit per cell; row i of the matrix spans y ∈ [rows − 1 − i, rows − i].
      pls->wind(0, cols, 0, rows);
      for (int i = 0; i < rows; ++i) {
        int total = 0;
        for (int v : m.counts[static_cast<size_t>(i)]) total += v;
        for (int j = 0; j < cols; ++j) {
          // The share of presentations of item i answered j: each cell its own filled rectangle.
          const double share =
              total ? static_cast<double>(m.counts[static_cast<size_t>(i)][static_cast<size_t>(j)]) / total
                    : 0.0;
          const auto rgb = heatmapColour(share);
          pls->scol0(kFill, rgb[0], rgb[1], rgb[2]);
          pls->col0(kFill);
          const PLFLT y0 = rows - 1 - i, xs[4] = {PLFLT(j), PLFLT(j + 1), PLFLT(j + 1), PLFLT(j)},
                      ys[4] = {y0, y0, y0 + 1, y0 + 1};
          pls->fill(4, xs, ys);
        }
      }
      pls->col0(1);
      pls->box("bc", 0, 0, "bc", 0, 0);
      pls->schr(0, 0.55);
      for (int j = 0; j < cols; ++j)
        pls->mtex("bv", 0.5, (j + 0.5) / cols, 1.0, m.responses[static_cast<size_t>(j)].c_str());
      for (int i = 0; i < rows; ++i)
        pls->mtex("lv", 0.5, (rows - 1 - i + 0.5) / rows, 1.0, m.stimuli[static_cast<size_t>(i)].c_str());
      pls->schr(0, 0.9);
      pls->mtex("t", 1.5, 0.5, 0.5, out.title.c_str());
      pls->mtex("b", 5.0, 0.5, 0.5, "response");
      pls->mtex("l", 6.0, 0.5, 0.5, "presented");
    }  // the stream's destructor finishes the file
    file.commit();
    out.files.push_back(file.target());
  }
  return out;
}

// One subject's adaptive tracks: SNR against the trial of the track, one line
// per condition, the reversal points marked "R"; the SRTs in the note.
Chart trackChart(const Analysis& a, const std::string& subject) {
  Chart c;
  c.title = "Adaptive tracks, subject " + subject;
  c.xlabel = "trial of the track";
  c.ylabel = "SNR (dB)";
  double lo = 1e9, hi = -1e9, last = 1;
  std::string srts;
  for (const TrackResult& t : a.adaptive->tracks) {
    if (t.subject != subject) continue;
    const auto k =
        static_cast<int>(std::find(a.design.conditions.begin(), a.design.conditions.end(), t.condition) -
                         a.design.conditions.begin());
    Series s;
    s.name = t.condition;
    s.condition = k;
    for (const TrackPoint& p : t.points) {
      s.x.push_back(p.track_trial + 1.0);
      s.y.push_back(p.snr_db);
      s.marks.push_back(p.reversal ? "R" : "");
      lo = std::min(lo, p.snr_db), hi = std::max(hi, p.snr_db), last = std::max(last, p.track_trial + 1.0);
    }
    c.series.push_back(std::move(s));
    char b[160];
    if (t.srt_db)
      std::snprintf(b, sizeof b, "%s%s %.1f dB", srts.empty() ? "" : ", ", t.condition.c_str(), *t.srt_db);
    else
      std::snprintf(b, sizeof b, "%s%s no SRT", srts.empty() ? "" : ", ", t.condition.c_str());
    srts += b;
  }
  c.xmin = 0, c.xmax = last + 1, c.ymin = lo - 4, c.ymax = hi + 0.35 * (hi - lo + 8) + 4;
  c.note = {"R: a reversal point; SRT = mean SNR of the last reversals (docs/adaptive.md)", "SRT: " + srts};
  return c;
}

std::vector<PlotFile> writePlots(const Analysis& a, const fs::path& dir) {
  std::vector<PlotFile> out;
  if (a.adaptive) {
    for (const std::string& subject : a.design.subjects)
      out.push_back(renderChart(trackChart(a, subject), dir, "track_" + subject, false));
    return out;
  }
  out.push_back(renderChart(fig14(a), dir, "fig14_percent_correct"));
  if (a.design.conditions.size() > 1 && !a.tables.gains.empty())
    out.push_back(renderChart(gainsChart(a), dir, "gains"));
  if (!a.psychometric.empty()) out.push_back(renderChart(psychometricChart(a), dir, "psychometric"));
  if (a.confusions)
    for (const auto& m : a.confusions->matrices) out.push_back(writeHeatmap(m, dir));
  return out;
}

}  // namespace fala::analysis
