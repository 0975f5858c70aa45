// The figures of `fala articulation` (docs/articulation.md). Speeds come from
// eq. 1's analytic velocity sampled at ArticulationOptions::sampleRate_hz,
// accelerations from a central difference of it (eq. 1 is C¹, not C², so the
// acceleration jumps at knots; the peak is the largest of those values).
#include "fala/motion/articulation_report.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace fala::motion {
namespace {

using visemes::P1;
using visemes::P3;
using Contact = visemes::Viseme::Contact;

constexpr double kTouch_mm = 1e-6;          // aperture at or below this: the lips touch
constexpr double kMinTransition_mm = 0.01;  // a knot pair moving less is a hold, not a transition

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string phoneAt(const visemes::VisemeTrack& track, double t_s) {
  for (const auto& s : track)
    if (t_s >= s.start_s && t_s < s.end_s) return s.phone == phonetics::kPause ? std::string() : s.phone;
  return {};
}

void measurePoints(const FiducialTrajectory& tr, const visemes::VisemeTrack& track,
                   const ArticulationOptions& o, ArticulationFigures& f) {
  const double t0 = track.front().start_s, t1 = track.back().end_s, dt = 1.0 / o.sampleRate_hz;
  const double h = 0.25 * dt;
  for (double t = t0; t <= t1 + 1e-12; t += dt) {
    const Posture v = tr.velocity(t), vBefore = tr.velocity(t - h), vAfter = tr.velocity(t + h);
    for (int p = 0; p < visemes::kFiducialCount; ++p) {
      PointFigures& pf = f.points[static_cast<size_t>(p)];
      const double speed = glm::length(v.p[p]);
      const double accel = glm::length(vAfter.p[p] - vBefore.p[p]) / (2 * h);
      if (speed > pf.peakSpeed_mm_s) pf.peakSpeed_mm_s = speed, pf.peakSpeedAt_s = t;
      if (accel > pf.peakAcceleration_mm_s2) pf.peakAcceleration_mm_s2 = accel, pf.peakAccelerationAt_s = t;
    }
  }
  std::vector<double> spans;
  for (int p = 0; p < visemes::kFiducialCount; ++p) {
    PointFigures& pf = f.points[static_cast<size_t>(p)];
    pf.peakSpeedPhone = phoneAt(track, pf.peakSpeedAt_s);
    const auto& ks = tr.pointKnots(p);
    for (size_t i = 0; i + 1 < ks.size(); ++i) {
      const double move = glm::length(ks[i + 1].value - ks[i].value), span = ks[i + 1].t_s - ks[i].t_s;
      if (move < kMinTransition_mm) continue;
      pf.transitionPeaks_mm_s.push_back(1.5 * move / span);
      spans.push_back(span);
    }
    pf.transitionP99_mm_s = percentile(pf.transitionPeaks_mm_s, 0.99);
  }
  if (!spans.empty()) {
    f.shortestTransition_s = *std::min_element(spans.begin(), spans.end());
    f.medianTransition_s = percentile(spans, 0.5);
  }
}

// How far a segment's constriction is from contact at t: the aperture for a
// bilabial (≤ 0: touching), P3's distance to its target for a labiodental.
double missAt(const FiducialTrajectory& tr, const visemes::VisemeSegment& s, double t, double restGap) {
  const Posture q = tr.at(t);
  if (s.contact == Contact::Bilabial) return restGap + q.p[P1].y - q.p[P3].y;
  return glm::length(q.p[P3] - s.target.p[P3]);
}

ContactFigures measureContact(const FiducialTrajectory& tr, const visemes::VisemeTrack& track, size_t i,
                              const ArticulationOptions& o) {
  const visemes::VisemeSegment& s = track[i];
  ContactFigures c{i, s.phone, s.viseme, std::string(visemes::contactName(s.contact)), s.start_s, s.end_s};
  const double dt = 1.0 / o.sampleRate_hz, t0 = track.front().start_s, t1 = track.back().end_s;
  // Touching: the lips meet (bilabial) or the lower lip is at the teeth within the tolerance (labiodental).
  const double touch = s.contact == Contact::Bilabial ? kTouch_mm : o.contactTolerance_mm;
  auto touching = [&](double t) { return missAt(tr, s, t, o.restLipGap_mm) <= touch; };
  int in = 0, n = 0;
  for (double t = s.start_s; t < s.end_s; t += dt, ++n)
    in += missAt(tr, s, t, o.restLipGap_mm) <= o.contactTolerance_mm;
  c.shareInContact = n ? static_cast<double>(in) / n : 0.0;
  // The contact run that overlaps the interval: back from the onset if touching there, else the first touch
  // in it.
  double on = s.start_s;
  if (touching(on)) {
    while (on - dt >= t0 && touching(on - dt)) on -= dt;
  } else {
    while (on < s.end_s && !touching(on)) on += dt;
  }
  if (on < s.end_s) {
    double off = on;
    while (off + dt <= t1 && touching(off + dt)) off += dt;
    c.onsetOffset_s = on - s.start_s;
    const std::string before = phoneAt(track, on);
    c.closedFromRest = on <= t0 + dt || (before.empty() && on < s.start_s);
    c.releaseOffset_s = off - s.end_s;
    c.releasedInto = off + dt <= t1;
  }
  for (int64_t k = static_cast<int64_t>(std::ceil(s.start_s * o.fps - 1e-9)); frameTime(k, o.fps) < s.end_s;
       ++k) {
    ++c.frames;
    c.closedFrames += missAt(tr, s, frameTime(k, o.fps), o.restLipGap_mm) <= o.contactTolerance_mm;
  }
  return c;
}

}  // namespace

double visibleAperture_mm(const Posture& posture, double restLipGap_mm) {
  return std::max(0.0, restLipGap_mm + posture.p[P1].y - posture.p[P3].y);
}

ArticulationFigures measureArticulation(const FiducialTrajectory& tr, const visemes::VisemeTrack& track,
                                        const ArticulationOptions& o) {
  ArticulationFigures f;
  if (track.empty()) return f;
  f.duration_s = track.back().end_s - track.front().start_s;
  measurePoints(tr, track, o, f);
  for (size_t i = 0; i < track.size(); ++i)
    if (track[i].contact != Contact::None) f.contacts.push_back(measureContact(tr, track, i, o));
  const int64_t first = static_cast<int64_t>(std::ceil(track.front().start_s * o.fps - 1e-9));
  double previous = visibleAperture_mm(tr.at(frameTime(first, o.fps)), o.restLipGap_mm);
  for (int64_t k = first + 1; frameTime(k, o.fps) <= track.back().end_s; ++k) {
    const double a = visibleAperture_mm(tr.at(frameTime(k, o.fps)), o.restLipGap_mm);
    if (std::abs(a - previous) > f.maxFrameApertureChange_mm)
      f.maxFrameApertureChange_mm = std::abs(a - previous),
      f.maxFrameApertureChangeAt_s = frameTime(k, o.fps);
    previous = a;
  }
  return f;
}

}  // namespace fala::motion
