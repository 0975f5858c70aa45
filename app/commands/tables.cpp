#include "commands/tables.h"

#include <cstdio>

namespace fala::cli {

std::string visemeTable(const visemes::VisemeTrack& track, bool withRule) {
  std::string text = withRule ? "start_s\tend_s\tphone\tviseme\ttarget_s\trule\n"
                              : "start_s\tend_s\tphone\tviseme\ttarget_s\n";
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
  return motion::trajectoryCsv(trajectory, fps, frames);
}

}  // namespace fala::cli
