// The articulation plot of `fala articulation`: three panels against time —
// the lip aperture a viewer sees (with the aimed aperture below contact),
// the vertical motion of P1, P3 and P4, and the speed of every point with its
// limit — phone boundaries dashed, contact segments shaded.
#include "fala/plots/articulation_plot.h"

#include <algorithm>
#include <array>
#include <vector>

#include <glm/geometric.hpp>
#include <plplot/plplot.h>

#include "fala/core/error.h"
#include "fala/motion/articulation_limits.h"
#include "fala/motion/articulation_report.h"
#include "fala/plots/plot_file.h"

namespace fala::plots {
using namespace motion;
namespace {

using Contact = visemes::Viseme::Contact;

struct Samples {
  std::vector<double> t, visible, aimed;
  std::array<std::vector<double>, 3> y;  // P1y, P3y, P4y
  std::array<std::vector<double>, visemes::kFiducialCount> speed;
};

Samples sampleTrajectory(const FiducialTrajectory& tr, const visemes::VisemeTrack& track, double restGap) {
  Samples s;
  const double t0 = track.front().start_s, t1 = track.back().end_s;
  for (int i = 0; i <= 2000; ++i) {
    const double t = t0 + (t1 - t0) * i / 2000.0;
    const Posture q = tr.at(t), v = tr.velocity(t);
    s.t.push_back(t);
    s.aimed.push_back(restGap + q.p[visemes::P1].y - q.p[visemes::P3].y);
    s.visible.push_back(std::max(0.0, s.aimed.back()));
    s.y[0].push_back(q.p[visemes::P1].y), s.y[1].push_back(q.p[visemes::P3].y),
        s.y[2].push_back(q.p[visemes::P4].y);
    for (int p = 0; p < visemes::kFiducialCount; ++p)
      s.speed[static_cast<size_t>(p)].push_back(glm::length(v.p[p]));
  }
  return s;
}

std::pair<double, double> range(const std::vector<const std::vector<double>*>& series) {
  double lo = 0, hi = 1;
  for (const auto* v : series)
    for (double x : *v) lo = std::min(lo, x), hi = std::max(hi, x);
  const double pad = 0.12 * (hi - lo);
  return {lo - pad, hi + 2.0 * pad};
}

void frame(const visemes::VisemeTrack& track, double ymin, double ymax, const char* ylabel,
           const char* xlabel, const std::string& title, bool labels) {
  pladv(0);
  plvpor(0.08, 0.82, xlabel[0] ? 0.20 : 0.12, 0.86);
  plwind(track.front().start_s, track.back().end_s, ymin, ymax);
  for (const auto& s : track) {
    if (s.contact != Contact::None) {  // contact segments shaded
      plcol0(s.contact == Contact::Bilabial ? 11 : 12);
      const PLFLT xs[4] = {s.start_s, s.end_s, s.end_s, s.start_s}, ys[4] = {ymin, ymin, ymax, ymax};
      plfill(4, xs, ys);
    }
    plcol0(7);
    pllsty(2);
    const PLFLT xs[2] = {s.start_s, s.start_s}, ys[2] = {ymin, ymax};
    plline(2, xs, ys);
    pllsty(1);
    if (labels && s.phone != phonetics::kPause) {
      plcol0(15);
      plptex(0.5 * (s.start_s + s.end_s), ymax - 0.07 * (ymax - ymin), 0, 0, 0.5, s.phone.c_str());
    }
  }
  plcol0(15);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pllab(xlabel, ylabel, title.c_str());
}

void curve(const std::vector<double>& t, const std::vector<double>& y, int colour, int style,
           const char* label, double legendY) {
  plcol0(colour);
  pllsty(style);
  plwidth(2.0);
  plline(static_cast<PLINT>(t.size()), t.data(), y.data());
  plwidth(1.0);
  pllsty(1);
  plmtex("rv", 1.0, legendY, 0.0, label);
}

}  // namespace

void plotArticulation(const FiducialTrajectory& tr, const visemes::VisemeTrack& track,
                      const ArticulationOptions& o, const std::filesystem::path& out,
                      const std::string& title) {
  if (track.empty()) throw Error("nothing to plot: the viseme track is empty");
  const Samples s = sampleTrajectory(tr, track, o.restLipGap_mm);
  const ArticulationLimits& limits = ArticulationLimits::builtin();
  PageOptions page;
  page.width_px = 1400, page.height_px = 1000, page.rows = 3;
  page.beforeInit = [](plstream& pls) {
    pls.scol0(11, 255, 228, 196);  // bilabial contact: light orange
    pls.scol0(12, 210, 230, 255);  // labiodental contact: light blue
    pls.scol0(7, 150, 150, 150);
  };
  PlotFile file(out, page);
  file.stream();  // current for the C calls below
  auto [a0, a1] = range({&s.visible, &s.aimed});
  frame(track, a0, a1, "lip aperture (mm)", "", title, true);
  curve(s.t, s.visible, 1, 1, "seen", 0.85);
  curve(s.t, s.aimed, 9, 2, "aimed", 0.70);
  auto [y0, y1] = range({&s.y[0], &s.y[1], &s.y[2]});
  frame(track, y0, y1, "vertical (mm)", "", "", false);
  curve(s.t, s.y[0], 9, 1, "P1y upper lip", 0.85);
  curve(s.t, s.y[1], 1, 1, "P3y lower lip", 0.70);
  curve(s.t, s.y[2], 3, 1, "P4y chin", 0.55);
  std::vector<const std::vector<double>*> speeds;
  for (const auto& v : s.speed) speeds.push_back(&v);
  auto [v0, v1] = range(speeds);
  v1 = std::max(v1, 1.15 * limits.maxSpeed_mm_s[visemes::P3]);
  frame(track, 0, v1, "speed (mm/s)", "time (s)", "", false);
  const int colours[4] = {9, 10, 1, 3};
  const char* names[4] = {"P1 upper lip", "P2 corner", "P3 lower lip", "P4 chin"};
  for (int p = 0; p < visemes::kFiducialCount; ++p)
    curve(s.t, s.speed[static_cast<size_t>(p)], colours[p], 1, names[p], 0.85 - 0.15 * p);
  const std::vector<double> lt = {s.t.front(), s.t.back()};
  curve(lt, {limits.maxSpeed_mm_s[visemes::P3], limits.maxSpeed_mm_s[visemes::P3]}, 1, 3, "P3 limit", 0.25);
  curve(lt, {limits.maxSpeed_mm_s[visemes::P1], limits.maxSpeed_mm_s[visemes::P1]}, 9, 3, "P1 limit", 0.10);
  file.commit();
}

}  // namespace fala::plots
