#include "fala/analysis/plots.h"

#include <plstream.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "fala/analysis/logatomes.h"
#include "fala/analysis/report.h"
#include "fala/core/error.h"
#include "fala/core/files.h"

namespace fala::analysis {

namespace {

namespace fs = std::filesystem;

// Colour map 0: 0 background white, 1 axes black, then one colour per series
// (Okabe & Ito 2008 colour-blind-safe palette).
constexpr int kPalette[][3] = {{255, 255, 255}, {0, 0, 0},      {0, 0, 0},       {230, 159, 0},
                               {0, 114, 178},   {0, 158, 115},  {213, 94, 0},    {204, 121, 167},
                               {86, 180, 233},  {240, 228, 66}, {128, 128, 128}, {200, 200, 200}};
constexpr int kGrid = 11;

struct Series {
  std::string name;
  std::vector<double> x, y, lo, hi;  ///< lo/hi empty: no error bars
  bool points = true, line = true;
  int color = -1;  ///< colour-map-0 index; −1: by series order
};

struct Chart {
  std::string title, xlabel, ylabel;
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  std::vector<Series> series;
  std::vector<double> hline;  ///< horizontal reference lines
};

std::unique_ptr<plstream> openStream(const char* device, const fs::path& file, int w, int h) {
  auto pls = std::make_unique<plstream>();
  pls->sdev(device);
  pls->sfnam(file.c_str());
  pls->spage(0, 0, w, h, 0, 0);
  PLINT r[12], g[12], b[12];
  for (int i = 0; i < 12; ++i) r[i] = kPalette[i][0], g[i] = kPalette[i][1], b[i] = kPalette[i][2];
  pls->scmap0(r, g, b, 12);
  pls->init();
  return pls;
}

void drawChart(plstream& pls, const Chart& c) {
  pls.adv(0);
  pls.vpor(0.1, 0.95, 0.12, 0.9);
  pls.wind(c.xmin, c.xmax, c.ymin, c.ymax);
  pls.col0(kGrid);
  pls.lsty(2);
  pls.box("g", 0, 0, "g", 0, 0);
  pls.lsty(1);
  pls.col0(1);
  pls.width(1.0);
  pls.box("bcnst", 0, 0, "bcnstv", 0, 0);
  pls.lab(c.xlabel.c_str(), c.ylabel.c_str(), c.title.c_str());
  for (double y : c.hline) {
    const PLFLT xs[2] = {c.xmin, c.xmax}, ys[2] = {y, y};
    pls.col0(10);
    pls.line(2, xs, ys);
  }
  std::vector<PLINT> opts, colors, lstyles, symbolColors, symbolNumbers;
  std::vector<PLFLT> widths, scales;
  std::vector<const char*> texts, symbols;
  for (size_t k = 0; k < c.series.size(); ++k) {
    const Series& s = c.series[k];
    const PLINT col = s.color >= 0 ? s.color : static_cast<PLINT>(3 + k % 7);
    pls.col0(col);
    pls.width(2.0);
    const PLINT n = static_cast<PLINT>(s.x.size());
    if (s.line) pls.line(n, s.x.data(), s.y.data());
    pls.ssym(0, 1.8);
    if (s.points) pls.poin(n, s.x.data(), s.y.data(), 17);
    pls.ssym(0, 1.0);
    pls.width(1.5);
    if (!s.lo.empty()) pls.erry(n, s.x.data(), s.lo.data(), s.hi.data());
    opts.push_back((s.line ? PL_LEGEND_LINE : 0) | (s.points ? PL_LEGEND_SYMBOL : 0));
    colors.push_back(col), lstyles.push_back(1), widths.push_back(2.0), symbolColors.push_back(col);
    scales.push_back(1.0), symbolNumbers.push_back(1), texts.push_back(s.name.c_str()),
        symbols.push_back("#(850)");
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

Chart fig14(const Analysis& a) {
  const Design& d = a.design;
  Chart c{"Percentage of correct responses (cf. Fig. 14), Wilson 95% CI", "SNR (dB)", "correct (%)"};
  c.xmin = d.snrs_db.front() - 2, c.xmax = d.snrs_db.back() + 2, c.ymin = 0, c.ymax = 100;
  for (const auto& cond : d.conditions) {
    Series s{cond};
    for (const auto& r : a.tables.percent_correct)
      if (r.condition == cond && r.count.n > 0)
        s.x.push_back(r.snr_db), s.y.push_back(r.percent), s.lo.push_back(r.wilson.lo),
            s.hi.push_back(r.wilson.hi);
    c.series.push_back(s);
  }
  c.hline = {100.0 * a.options.chance.value_or(kChance28)};  // chance: 1/28 with 27 logatomes + "none"
  return c;
}

Chart gainsChart(const Analysis& a) {
  const Design& d = a.design;
  Chart c{"Gain over " + d.conditions.front() + " (percentage points)", "SNR (dB)", "gain (pp)"};
  c.xmin = d.snrs_db.front() - 2, c.xmax = d.snrs_db.back() + 2;
  double lo = 0, hi = 10;
  for (size_t k = 1; k < d.conditions.size(); ++k) {
    Series s{d.conditions[k]};
    for (const auto& g : a.tables.gains)
      if (g.condition == d.conditions[k]) s.x.push_back(g.snr_db), s.y.push_back(g.gain_pp);
    for (double v : s.y) lo = std::min(lo, v), hi = std::max(hi, v);
    c.series.push_back(s);
  }
  c.ymin = std::floor(lo / 10) * 10 - 5, c.ymax = std::ceil(hi / 10) * 10 + 5;
  c.hline = {0.0};
  return c;
}

Chart psychometricChart(const Analysis& a) {
  const Design& d = a.design;
  Chart c{"Psychometric functions (maximum likelihood)", "SNR (dB)", "correct (%)"};
  c.xmin = d.snrs_db.front() - 6, c.xmax = d.snrs_db.back() + 6, c.ymin = 0, c.ymax = 100;
  int color = 3;
  for (const auto& f : a.psychometric) {
    Series curve{f.condition + " fit"}, pts{f.condition};
    curve.points = false;
    curve.color = pts.color = color++;
    for (int i = 0; i <= 200; ++i) {
      const double x = c.xmin + (c.xmax - c.xmin) * i / 200.0;
      curve.x.push_back(x), curve.y.push_back(100 * psychometric(f.params, x));
    }
    pts.line = false;
    for (const auto& p : f.data) pts.x.push_back(p.snr_db), pts.y.push_back(100.0 * p.correct / p.n);
    c.series.push_back(curve);
    c.series.push_back(pts);
  }
  return c;
}

PlotFile renderHeatmap(const ConfusionMatrix& m, const fs::path& dir) {
  char name[96];
  std::snprintf(name, sizeof name, "confusion_%s_%gdB", m.condition.c_str(), m.snr_db);
  PlotFile out{
      name, "Confusions, " + m.condition + " at " + std::to_string(static_cast<int>(m.snr_db)) + " dB", {}};
  const int nx = static_cast<int>(m.responses.size()), ny = static_cast<int>(m.stimuli.size());
  std::vector<std::vector<PLFLT>> z(static_cast<size_t>(nx), std::vector<PLFLT>(static_cast<size_t>(ny)));
  double zmax = 1;
  for (int i = 0; i < ny; ++i)
    for (int j = 0; j < nx; ++j) {
      // row proportion: the share of presentations of item i answered j
      int row = 0;
      for (int v : m.counts[static_cast<size_t>(i)]) row += v;
      z[static_cast<size_t>(j)][static_cast<size_t>(ny - 1 - i)] =
          row ? static_cast<double>(m.counts[static_cast<size_t>(i)][static_cast<size_t>(j)]) / row : 0.0;
    }
  std::vector<const PLFLT*> rows;
  for (auto& col : z) rows.push_back(col.data());
  for (const auto& [device, ext] : {std::pair{"pngcairo", ".png"}, std::pair{"svgcairo", ".svg"}}) {
    AtomicOutput file(dir / (std::string(name) + ext));
    {
      auto pls = openStream(device, file.tempPath(), 760, 720);
      const PLFLT pos[2] = {0, 1}, r[2] = {1, 0.05}, g[2] = {1, 0.2}, b[2] = {1, 0.5};
      pls->scmap1l(true, 2, pos, r, g, b, nullptr);
      pls->adv(0);
      pls->vpor(0.14, 0.95, 0.14, 0.92);
      pls->wind(0, nx, 0, ny);
      pls->image(rows.data(), nx, ny, 0, nx, 0, ny, 0, zmax, 0, nx, 0, ny);
      pls->col0(1);
      pls->box("bc", 0, 0, "bc", 0, 0);
      pls->schr(0, 0.55);
      for (int j = 0; j < nx; ++j)
        pls->mtex("bv", 0.5, (j + 0.5) / nx, 1.0, m.responses[static_cast<size_t>(j)].c_str());
      for (int i = 0; i < ny; ++i)
        pls->mtex("lv", 0.5, (ny - 1 - i + 0.5) / ny, 1.0, m.stimuli[static_cast<size_t>(i)].c_str());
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

}  // namespace

std::vector<PlotFile> writePlots(const Analysis& a, const fs::path& dir) {
  std::vector<PlotFile> out;
  out.push_back(renderChart(fig14(a), dir, "fig14_percent_correct"));
  if (a.design.conditions.size() > 1) out.push_back(renderChart(gainsChart(a), dir, "gains"));
  if (!a.psychometric.empty()) out.push_back(renderChart(psychometricChart(a), dir, "psychometric"));
  if (a.confusions)
    for (const auto& m : a.confusions->matrices) out.push_back(renderHeatmap(m, dir));
  return out;
}

}  // namespace fala::analysis
