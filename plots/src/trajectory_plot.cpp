#include "fala/plots/trajectory_plot.h"

#include <algorithm>
#include <array>
#include <vector>

#include <plplot/plplot.h>

#include "fala/core/error.h"
#include "fala/plots/plot_file.h"

namespace fala::plots {
using namespace motion;
namespace {

struct Curve {
  int point;  // 0..3 = P1..P4
  int axis;   // 0 x, 1 y, 2 z
  const char* label;
  int colour;  // PLplot cmap0 index
};

struct Panel {
  const char* ylabel;
  std::vector<Curve> curves;
};

const std::array<Panel, 3> kPanels = {{
    {"vertical (mm)", {{0, 1, "P1y upper lip", 9}, {2, 1, "P3y lower lip", 1}, {3, 1, "P4y chin", 3}}},
    {"protrusion (mm)", {{0, 2, "P1z upper lip", 9}, {2, 2, "P3z lower lip", 1}}},
    {"spread (mm)", {{1, 0, "P2x mouth corner", 10}}},
}};

void markPhones(const visemes::VisemeTrack& track, double ymin, double ymax, bool labels) {
  for (const auto& s : track) {
    pllsty(2);
    plcol0(15);
    const PLFLT xs[2] = {s.start_s, s.start_s}, ys[2] = {ymin, ymax};
    plline(2, xs, ys);
    pllsty(1);
    if (s.phone == phonetics::kPause) continue;
    plcol0(8);
    const PLFLT tx[2] = {s.target_s, s.target_s}, ty[2] = {ymin, ymin + 0.06 * (ymax - ymin)};
    plline(2, tx, ty);
    if (labels) {
      plcol0(15);
      const std::string text = s.phone + " <" + s.viseme + ">";
      plptex(0.5 * (s.start_s + s.end_s), ymax - 0.08 * (ymax - ymin), 0, 0, 0.5, text.c_str());
    }
  }
}

void drawPanel(const Panel& panel, const std::vector<double>& t, const std::vector<Posture>& p,
               const visemes::VisemeTrack& track, bool first, bool last, const std::string& title) {
  double ymin = -1, ymax = 1;
  for (const auto& c : panel.curves)
    for (const auto& q : p) {
      ymin = std::min(ymin, q.p[c.point][c.axis]);
      ymax = std::max(ymax, q.p[c.point][c.axis]);
    }
  const double pad = 0.15 * (ymax - ymin);
  ymin -= pad;
  ymax += 1.8 * pad;  // room for the phone labels
  pladv(0);
  plvpor(0.08, 0.80, 0.12, 0.88);
  plwind(t.front(), t.back(), ymin, ymax);
  plcol0(15);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pllab(last ? "time (s)" : "", panel.ylabel, first ? title.c_str() : "");
  markPhones(track, ymin, ymax, first);
  std::vector<PLFLT> ys(t.size());
  double legendY = 0.85;
  for (const auto& c : panel.curves) {
    for (size_t i = 0; i < t.size(); ++i) ys[i] = p[i].p[c.point][c.axis];
    plcol0(c.colour);
    plwidth(2.0);
    plline(static_cast<PLINT>(t.size()), t.data(), ys.data());
    plwidth(1.0);
    plmtex("rv", 1.0, legendY, 0.0, c.label);
    legendY -= 0.15;
  }
}

}  // namespace

void plotTrajectory(const FiducialTrajectory& trajectory, const visemes::VisemeTrack& track,
                    const std::filesystem::path& out, const std::string& title) {
  if (track.empty()) throw Error("nothing to plot: the viseme track is empty");
  const double t0 = track.front().start_s, t1 = track.back().end_s;
  std::vector<double> t;
  std::vector<Posture> p;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(t0 + (t1 - t0) * i / 1000.0);
    p.push_back(trajectory.at(t.back()));
  }
  PageOptions page;
  page.width_px = 1400, page.height_px = 900, page.rows = static_cast<int>(kPanels.size());
  PlotFile file(out, page);
  file.stream();  // current for the C calls below
  for (size_t i = 0; i < kPanels.size(); ++i)
    drawPanel(kPanels[i], t, p, track, i == 0, i + 1 == kPanels.size(), title);
  file.commit();
}

}  // namespace fala::plots
