// The paper timing: from a viseme track to the ordered knots of the
// trajectory, one knot per spoken segment at its target instant, rest knots in
// the leading and trailing silence and inside long pauses. Rules and their
// reasons: docs/trajectories.md.
#include <algorithm>

#include "fala/motion/trajectory.h"

#include "timing_internal.h"

namespace fala::motion {
namespace {

using visemes::VisemeSegment;
using visemes::VisemeTrack;

constexpr double kMinKnotGap_s = 1e-6;  // knots closer than this are not distinct

bool isPause(const VisemeSegment& s) {
  return s.phone == phonetics::kPause;
}

Knot restKnot(double t_s) {
  return Knot{t_s, Posture{}, "rest", false};
}

// The spoken segments' targets in order. A target that would not come after
// the previous one (a negative relative instant after a short segment) is
// moved halfway between the previous target and its own segment's end, which
// keeps it inside its segment and the knots strictly increasing.
std::vector<Knot> speechTargets(const VisemeTrack& track, std::vector<size_t>& segmentOf) {
  std::vector<Knot> out;
  for (size_t i = 0; i < track.size(); ++i) {
    const VisemeSegment& s = track[i];
    if (isPause(s)) continue;
    Knot k{s.target_s, s.target, s.viseme, false};
    if (!out.empty() && k.t_s <= out.back().t_s + kMinKnotGap_s) {
      k.t_s = out.back().t_s + 0.5 * (s.end_s - out.back().t_s);
      k.moved = true;
    }
    out.push_back(std::move(k));
    segmentOf.push_back(i);
  }
  return out;
}

// Total pause time between two track indices (exclusive), and its span.
struct PauseSpan {
  double duration_s = 0;
  double start_s = 0;
  double end_s = 0;
};

PauseSpan pauseBetween(const VisemeTrack& track, size_t from, size_t to) {
  PauseSpan p;
  bool first = true;
  for (size_t i = from + 1; i < to; ++i) {
    if (!isPause(track[i])) continue;
    if (first) p.start_s = track[i].start_s;
    first = false;
    p.end_s = track[i].end_s;
    p.duration_s += track[i].end_s - track[i].start_s;
  }
  return p;
}

// A long inner pause returns to rest: rest from `release` after the previous
// target until `anticipation` before the next, or a single rest knot in the
// pause's middle when those overlap.
void addPauseRest(const PauseSpan& pause, double prev_s, double next_s, const TrajectoryOptions& o,
                  std::vector<Knot>& knots) {
  const double mid = 0.5 * (pause.start_s + pause.end_s);
  const double a = std::min(prev_s + o.release_s, mid);
  const double b = std::max(next_s - o.anticipation_s, mid);
  auto push = [&](double t) {
    if (t > knots.back().t_s + kMinKnotGap_s && t < next_s - kMinKnotGap_s) knots.push_back(restKnot(t));
  };
  if (b - a > kMinKnotGap_s) {
    push(a);
    push(b);
  } else {
    push(mid);
  }
}

}  // namespace

FiducialTrajectory paperTrajectory(const VisemeTrack& track, const TrajectoryOptions& options) {
  std::vector<size_t> segmentOf;
  const std::vector<Knot> targets = speechTargets(track, segmentOf);
  if (targets.empty()) return FiducialTrajectory{};

  std::vector<Knot> knots;
  // Leading silence: rest until the anticipation window before the first target.
  const double lead = std::max(track.front().start_s, targets.front().t_s - options.anticipation_s);
  if (lead < targets.front().t_s - kMinKnotGap_s) knots.push_back(restKnot(lead));

  for (size_t j = 0; j < targets.size(); ++j) {
    if (j > 0) {
      const PauseSpan pause = pauseBetween(track, segmentOf[j - 1], segmentOf[j]);
      if (pause.duration_s >= options.longPause_s)
        addPauseRest(pause, targets[j - 1].t_s, targets[j].t_s, options, knots);
    }
    knots.push_back(targets[j]);
  }

  // Trailing silence: back at rest `release` after the last target.
  const double tail = std::min(track.back().end_s, targets.back().t_s + options.release_s);
  if (tail > targets.back().t_s + kMinKnotGap_s) knots.push_back(restKnot(tail));
  return FiducialTrajectory(std::move(knots));
}

}  // namespace fala::motion
