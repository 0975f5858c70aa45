#include "commands/tables.h"

#include <cstdio>

namespace fala::cli {

std::string visemeTable(const visemes::VisemeTrack& track, bool withRule) {
  std::string text = withRule ? "start_s\tend_s\tphone\tviseme\ttarget_s\trule\n" : "start_s\tend_s\tphone\tviseme\ttarget_s\n";
  char row[256];
  for (const visemes::VisemeSegment& s : track) {
    std::snprintf(row, sizeof row, "%.6f\t%.6f\t", s.start_s, s.end_s);
    text += row;
    text += s.phone + "\t" + s.viseme + "\t";
    std::snprintf(row, sizeof row, "%.6f", s.target_s);
    text += row;
    if (withRule) text += "\t" + s.rule;
    text += "\n";
  }
  return text;
}

std::string trajectoryTable(const motion::FiducialTrajectory& trajectory, double fps, int64_t frames) {
  std::string text = "t_s,P1x,P1y,P1z,P2x,P2y,P2z,P3x,P3y,P3z,P4x,P4y,P4z\n";
  text.reserve(static_cast<size_t>(frames) * 100 + text.size());
  char row[512];
  for (int64_t k = 0; k < frames; ++k) {
    const double t = motion::frameTime(k, fps);
    const visemes::Posture p = trajectory.at(t);
    const int n = std::snprintf(row, sizeof row, "%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                                t, p.p[0].x, p.p[0].y, p.p[0].z, p.p[1].x, p.p[1].y, p.p[1].z, p.p[2].x,
                                p.p[2].y, p.p[2].z, p.p[3].x, p.p[3].y, p.p[3].z);
    text.append(row, static_cast<size_t>(n));
  }
  return text;
}

}  // namespace fala::cli
