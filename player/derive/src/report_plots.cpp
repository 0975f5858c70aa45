// The report's figures (PNG and SVG, PLplot as in player/motion): trajectories
// with the detected instants and phone boundaries (as Figs. 3–5), the
// Davies-Bouldin index against K, per-viseme target scatter, the TMJ (Figs. 6, 8).
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include <plplot/plplot.h>

#include "fala/core/files.h"
#include "fala/derive/derive.h"

namespace fala::derive {
namespace {

/// Draws one figure into `base`.png and `base`.svg.
void figure(const std::filesystem::path& base, int panels, const std::function<void()>& draw) {
  for (const char* ext : {".png", ".svg"}) {
    std::filesystem::path out = base;
    out += ext;
    AtomicOutput file(out);
    plsdev(std::string(ext) == ".svg" ? "svgcairo" : "pngcairo");
    plsfnam(file.tempPath().c_str());
    plspage(0, 0, 1400, 260 * std::max(panels, 3), 0, 0);
    plscolbg(255, 255, 255);
    plscol0(15, 0, 0, 0);
    plssub(1, panels);
    plinit();
    draw();
    plend();
    file.commit();
  }
}

void frame(double x0, double x1, double y0, double y1, const std::string& xl, const std::string& yl,
           const std::string& title) {
  pladv(0);
  plvpor(0.08, 0.85, 0.15, 0.85);
  if (y1 - y0 < 1e-9) {
    y0 -= 1;
    y1 += 1;
  }
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  plwind(x0, x1, y0, y1);
  plcol0(15);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pllab(xl.c_str(), yl.c_str(), title.c_str());
}

constexpr int kColours[] = {1, 3, 9, 10, 11, 12, 13, 14, 2, 4, 5, 6, 7, 8};

void trajectories(const DeriveResult& r, size_t ri, const std::filesystem::path& base) {
  const Recording& rec = r.recordings[ri];
  const auto& tr = rec.tracks;
  std::vector<double> t(tr.size());
  for (size_t k = 0; k < tr.size(); ++k) t[k] = tr.time(k);
  figure(base, 4, [&] {
    for (int p = 0; p < 4; ++p) {
      double lo = -1, hi = 1;
      for (const auto& s : tr.points)
        for (int a = 0; a < 3; ++a) {
          const double v = s[p][a] - rec.restPosition[p][a];
          if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
        }
      const double pad = 0.15 * (hi - lo);
      lo -= pad;
      hi += 2 * pad;
      frame(t.front(), t.back(), lo, hi, p == 3 ? "time (s)" : "", "P" + std::to_string(p + 1) + " (mm)",
            p == 0
                ? rec.tracksFile.filename().string() + ": displacement from rest, phones and detected targets"
                : "");
      for (const auto& ph : rec.transcription.phones) {
        pllsty(2);
        plcol0(7);
        const PLFLT xs[2] = {ph.start_s, ph.start_s}, ys[2] = {lo, hi};
        plline(2, xs, ys);
        pllsty(1);
        if (p == 0 && !ph.isPause()) {
          plcol0(15);
          plptex(0.5 * (ph.start_s + ph.end_s), hi - 0.08 * (hi - lo), 0, 0, 0.5, ph.ipa.c_str());
        }
      }
      const char* names[3] = {"x", "y", "z"};
      std::vector<PLFLT> ys(tr.size());
      for (int a = 0; a < 3; ++a) {
        for (size_t k = 0; k < tr.size(); ++k) ys[k] = tr.points[k][p][a] - rec.restPosition[p][a];
        plcol0(kColours[a]);
        plwidth(2);
        plline(static_cast<PLINT>(t.size()), t.data(), ys.data());
        plwidth(1);
        plmtex("rv", 1.0, 0.8 - 0.15 * a, 0.0, names[a]);
      }
      plcol0(15);
      for (const auto& tok : r.tokens)
        if (tok.recording == ri && tok.found[p]) {
          const PLFLT xs[2] = {tok.instant_s[p], tok.instant_s[p]}, yv[2] = {lo, lo + 0.12 * (hi - lo)};
          plwidth(3);
          plline(2, xs, yv);
          plwidth(1);
        }
    }
  });
}

void daviesBouldinPlot(const DeriveResult& r, const std::filesystem::path& base) {
  int kmax = 2;
  double dbmax = 0.5;
  for (const auto& g : r.groups)
    for (const auto& k : g.search.perK)
      if (std::isfinite(k.bestDaviesBouldin))
        kmax = std::max(kmax, k.k), dbmax = std::max(dbmax, k.bestDaviesBouldin);
  figure(base, 1, [&] {
    frame(1.5, kmax + 0.5, 0, dbmax * 1.1, "K (clusters)", "Davies-Bouldin index",
          "Davies-Bouldin index against K per homophene group (smallest over the restarts)");
    int c = 0;
    double ly = 0.95;
    for (const auto& g : r.groups) {
      if (g.search.perK.empty()) continue;
      std::vector<PLFLT> x, y;
      for (const auto& k : g.search.perK)
        if (std::isfinite(k.bestDaviesBouldin)) x.push_back(k.k), y.push_back(k.bestDaviesBouldin);
      const int col = kColours[c++ % 14];
      plcol0(col);
      plline(static_cast<PLINT>(x.size()), x.data(), y.data());
      plpoin(static_cast<PLINT>(x.size()), x.data(), y.data(), 4);
      const std::string label = g.group + " (K=" + std::to_string(g.search.chosen.k) + ")";
      plmtex("rv", 1.0, ly, 0.0, label.c_str());
      ly -= 0.05;
    }
  });
}

void targetScatter(const DeriveResult& r, const std::filesystem::path& base) {
  // Two views of the 12-D targets: protrusion P1z against jaw opening P4y, and
  // corner spread P2x against lip aperture P1y − P3y.
  struct View {
    const char* xl;
    const char* yl;
    std::function<double(const visemes::Posture&)> x, y;
  };
  const View views[2] = {
      {"P4y jaw (mm)", "P1z upper-lip protrusion (mm)", [](const visemes::Posture& p) { return p.p[3].y; },
       [](const visemes::Posture& p) { return p.p[0].z; }},
      {"P1y - P3y lip aperture change (mm)", "P2x corner spread (mm)",
       [](const visemes::Posture& p) { return p.p[0].y - p.p[2].y; },
       [](const visemes::Posture& p) { return p.p[1].x; }}};
  std::map<std::pair<std::string, std::string>, std::string> visemeOf;
  for (const auto& g : r.groups)
    for (const auto& [ctx, v] : g.contextViseme) visemeOf[{g.group, ctx}] = v;
  std::map<std::string, int> colour;
  for (const auto& g : r.groups)
    for (const auto& v : g.visemes) colour.emplace(v.name, kColours[colour.size() % 14]);
  figure(base, 2, [&] {
    for (int vi = 0; vi < 2; ++vi) {
      const View& v = views[vi];
      double x0 = -1, x1 = 1, y0 = -1, y1 = 1;
      for (const auto& t : r.tokens)
        if (t.excluded.empty())
          x0 = std::min(x0, v.x(t.target)), x1 = std::max(x1, v.x(t.target)),
          y0 = std::min(y0, v.y(t.target)), y1 = std::max(y1, v.y(t.target));
      frame(x0 - 0.5, x1 + 0.5, y0 - 0.5, y1 + 0.5, v.xl, v.yl,
            vi == 0 ? "Per-token targets by viseme (dots) and viseme targets (names)" : "");
      for (const auto& t : r.tokens) {
        if (!t.excluded.empty()) continue;
        const auto it = visemeOf.find({t.group, t.context});
        plcol0(it == visemeOf.end() ? 15 : colour[it->second]);
        PLFLT x = v.x(t.target), y = v.y(t.target);
        plpoin(1, &x, &y, 1);
      }
      for (const auto& g : r.groups)
        for (const auto& dv : g.visemes) {
          plcol0(colour[dv.name]);
          plptex(v.x(dv.target), v.y(dv.target), 1, 0, 0.5, dv.name.c_str());
        }
    }
  });
}

void tmjPlot(const DeriveResult& r, const std::filesystem::path& base) {
  const Recording& rec = r.recordings.front();
  std::vector<PLFLT> t, th, ty, tz;
  for (size_t k = 0; k < rec.tracks.size(); ++k) {
    const auto& p4 = rec.tracks.points[k][3];
    if (std::isnan(p4.x)) continue;
    const TmjPoseMm pose = tmjPose(r.tmj, p4 - rec.restPosition[3]);
    t.push_back(rec.tracks.time(k));
    th.push_back(pose.deltaTheta_rad * 180 / std::numbers::pi);
    ty.push_back(pose.ty_mm);
    tz.push_back(pose.tz_mm);
  }
  if (t.size() < 2) return;
  auto range = [](const std::vector<PLFLT>& a, const std::vector<PLFLT>& b) {
    double lo = std::min(*std::min_element(a.begin(), a.end()), *std::min_element(b.begin(), b.end()));
    double hi = std::max(*std::max_element(a.begin(), a.end()), *std::max_element(b.begin(), b.end()));
    return std::pair{lo - 0.1 * (hi - lo) - 0.1, hi + 0.1 * (hi - lo) + 0.1};
  };
  figure(base, 2, [&] {
    auto [a0, a1] = range(th, th);
    frame(t.front(), t.back(), a0, a1, "", "rotation (deg)",
          "TMJ from the measured chin (eq. 2-4): " + rec.tracksFile.filename().string());
    plcol0(1);
    plline(static_cast<PLINT>(t.size()), t.data(), th.data());
    auto [b0, b1] = range(ty, tz);
    frame(t.front(), t.back(), b0, b1, "time (s)", "translation (mm)", "");
    plcol0(3);
    plline(static_cast<PLINT>(t.size()), t.data(), ty.data());
    plmtex("rv", 1.0, 0.8, 0.0, "t_y");
    plcol0(9);
    plline(static_cast<PLINT>(t.size()), t.data(), tz.data());
    plmtex("rv", 1.0, 0.65, 0.0, "t_z");
  });
}

}  // namespace

void writeReport(const DeriveResult& r, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  writeFileAtomic(dir / "derive.json", reportJson(r));
  const size_t shown = std::min<size_t>(r.recordings.size(), 6);
  for (size_t i = 0; i < shown; ++i)
    trajectories(r, i, dir / ("trajectories-" + r.recordings[i].tracksFile.stem().string()));
  daviesBouldinPlot(r, dir / "davies-bouldin");
  targetScatter(r, dir / "targets");
  if (r.tmj.ok && !r.recordings.empty()) tmjPlot(r, dir / "tmj");
}

}  // namespace fala::derive
