// The physiological timing (docs/trajectories.md, "Physiological timing"):
//  1. each point gets a knot at its own target instant (§IV: every point has
//     its own zero-velocity instant); a contact segment ([p b m], [f v]) gets
//     two, at its acoustic onset and release, so the contact is held between;
//  2. rest knots in silences, by the same rules as the paper timing;
//  3. undershoot: knot values are moved the least needed for eq. 1 between
//     consecutive knots to stay within the speed limits (Lindblom 1963);
//     contact and leading/trailing rest knots are fixed, always reached;
//  4. a bilabial closure aims beyond contact (Löfqvist & Gracco 1997), so the
//     lips touch before the onset knot: that knot is moved until the touch
//     falls on the acoustic onset (the release likewise), then 3 is redone.
// Eq. 1 still joins consecutive knots, so the curves stay C¹.
#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>

#include <glm/geometric.hpp>

#include "fala/motion/trajectory.h"

#include "timing_internal.h"

namespace fala::motion {
namespace {

using visemes::P1;
using visemes::P3;
using visemes::VisemeSegment;
using visemes::VisemeTrack;
using Contact = visemes::Viseme::Contact;
using Role = PointKnot::Role;
using PointKnots = std::array<std::vector<PointKnot>, visemes::kFiducialCount>;

constexpr double kMinKnotGap_s = 1e-6;  // knots closer than this are not distinct
constexpr double kMinHold_s = 0.002;    // a contact shorter than this is one knot
// Eq. 1's peak speed is 1.5 |R − L| / (t_R − t_L), at the middle of the segment.
constexpr double kHermitePeak = 1.5;
constexpr double kTolerance_mm = 1e-7;
constexpr int kContactRounds = 8;
constexpr double kContactTolerance_s = 0.0005;
constexpr double kSearch_s = 0.3;  // contact timed to the acoustic boundary within this

bool isPause(const VisemeSegment& s) {
  return s.phone == phonetics::kPause;
}

bool isContact(const VisemeSegment& s) {
  return s.contact != Contact::None && s.end_s - s.start_s > kMinHold_s;
}

// The points a contact always brings to its target: both lips at a bilabial
// closure, the lower lip at a labiodental one.
bool fixes(Contact c, int p) {
  if (c == Contact::Bilabial) return p == P1 || p == P3;
  if (c == Contact::Labiodental) return p == P3;
  return false;
}

// A bilabial closure aims `overlap` beyond contact: each lip half of it.
glm::dvec3 aimOf(const VisemeSegment& s, int p, const ArticulationLimits& l) {
  glm::dvec3 v = s.target.p[p];
  if (s.contact == Contact::Bilabial && p == P1) v.y -= 0.5 * l.bilabialOverlap_mm;
  if (s.contact == Contact::Bilabial && p == P3) v.y += 0.5 * l.bilabialOverlap_mm;
  return v;
}

PointKnot knotAt(double t_s, const glm::dvec3& aim, const VisemeSegment& s, size_t segment, Role role,
                 bool fixed) {
  return PointKnot{t_s, aim, aim, s.viseme, role, fixed, false, segment};
}

// A knot not after the previous one goes halfway between it and `limit_s`.
void keepOrder(std::vector<PointKnot>& ks, PointKnot k, double limit_s) {
  if (!ks.empty() && k.t_s <= ks.back().t_s + kMinKnotGap_s) {
    k.t_s = ks.back().t_s + 0.5 * (limit_s - ks.back().t_s);
    k.moved = true;
  }
  ks.push_back(std::move(k));
}

// Step 1 for point p: the knots of the spoken segments, in order.
std::vector<PointKnot> speechKnots(const VisemeTrack& track, int p, const ArticulationLimits& l) {
  std::vector<PointKnot> ks;
  for (size_t i = 0; i < track.size(); ++i) {
    const VisemeSegment& s = track[i];
    if (isPause(s)) continue;
    const glm::dvec3 aim = aimOf(s, p, l);
    if (!isContact(s)) {
      keepOrder(ks, knotAt(s.pointTarget_s[static_cast<size_t>(p)], aim, s, i, Role::Target, false), s.end_s);
      continue;
    }
    const double off = s.end_s + l.contactReleaseOffset_s;
    keepOrder(ks,
              knotAt(s.start_s + l.contactOnsetOffset_s, aim, s, i, Role::ContactOnset, fixes(s.contact, p)),
              off);
    PointKnot release = knotAt(off, aim, s, i, Role::ContactRelease, fixes(s.contact, p));
    release.t_s = std::max(release.t_s, ks.back().t_s + kMinHold_s);
    ks.push_back(std::move(release));
  }
  return ks;
}

PointKnot restKnot(double t_s, size_t segment, bool fixed) {
  return PointKnot{t_s, glm::dvec3(0.0), glm::dvec3(0.0), "rest", Role::Rest, fixed, false, segment};
}

double pauseTimeBetween(const VisemeTrack& track, size_t from, size_t to, double& start, double& end) {
  double total = 0;
  bool first = true;
  for (size_t i = from + 1; i < to; ++i) {
    if (!isPause(track[i])) continue;
    if (first) start = track[i].start_s;
    first = false;
    end = track[i].end_s;
    total += track[i].end_s - track[i].start_s;
  }
  return total;
}

// Step 2: rest before, after and inside long pauses (the paper timing's rules).
std::vector<PointKnot> withRest(const VisemeTrack& track, const std::vector<PointKnot>& speech,
                                const TrajectoryOptions& o) {
  std::vector<PointKnot> ks;
  const double lead = std::max(track.front().start_s, speech.front().t_s - o.anticipation_s);
  if (lead < speech.front().t_s - kMinKnotGap_s) ks.push_back(restKnot(lead, speech.front().segment, true));
  for (size_t j = 0; j < speech.size(); ++j) {
    if (j > 0 && speech[j].segment != speech[j - 1].segment) {
      double start = 0, end = 0;
      if (pauseTimeBetween(track, speech[j - 1].segment, speech[j].segment, start, end) >= o.longPause_s) {
        const double prev = speech[j - 1].t_s, next = speech[j].t_s, mid = 0.5 * (start + end);
        const double a = std::min(prev + o.release_s, mid), b = std::max(next - o.anticipation_s, mid);
        for (double t : b - a > kMinKnotGap_s ? std::vector<double>{a, b} : std::vector<double>{mid})
          if (t > ks.back().t_s + kMinKnotGap_s && t < next - kMinKnotGap_s)
            ks.push_back(restKnot(t, speech[j].segment, false));
      }
    }
    ks.push_back(speech[j]);
  }
  const double tail = std::min(track.back().end_s, speech.back().t_s + o.release_s);
  if (tail > speech.back().t_s + kMinKnotGap_s) ks.push_back(restKnot(tail, speech.back().segment, true));
  return ks;
}

// Moves the free ends of a pair so that their difference shrinks by `excess`
// (the Euclidean projection onto the pair's constraint). False if both are fixed.
bool split(PointKnot& a, PointKnot& b, const glm::dvec3& excess) {
  if (a.fixed && b.fixed) return false;
  const double wa = a.fixed ? 0.0 : (b.fixed ? 1.0 : 0.5);
  a.value += wa * excess;
  b.value -= (1.0 - wa) * excess;
  return true;
}

// One point's speed limit on the pair (i, i+1); returns the violation, mm.
double projectSpeed(std::vector<PointKnot>& ks, size_t i, double maxSpeed) {
  const double reach = maxSpeed * (ks[i + 1].t_s - ks[i].t_s) / kHermitePeak;
  const glm::dvec3 d = ks[i + 1].value - ks[i].value;
  const double len = glm::length(d);
  if (len <= reach + kTolerance_mm) return 0.0;
  return split(ks[i], ks[i + 1], d * (1.0 - reach / len)) ? len - reach : 0.0;
}

// The lip-aperture limit on pair i of P1 and P3 (their knots share times):
// g = Δ(P1y) − Δ(P3y) shrinks by its excess, shared by the free coordinates.
double projectAperture(std::vector<PointKnot>& up, std::vector<PointKnot>& lo, size_t i, double maxRate) {
  const double reach = maxRate * (up[i + 1].t_s - up[i].t_s) / kHermitePeak;
  const double g = (up[i + 1].value.y - up[i].value.y) - (lo[i + 1].value.y - lo[i].value.y);
  if (std::abs(g) <= reach + kTolerance_mm) return 0.0;
  const double excess = (std::abs(g) - reach) * (g > 0 ? 1.0 : -1.0);
  // ∂g/∂(P1y_i+1) = +1, ∂g/∂(P1y_i) = −1, ∂g/∂(P3y_i+1) = −1, ∂g/∂(P3y_i) = +1.
  PointKnot* vars[4] = {&up[i + 1], &up[i], &lo[i + 1], &lo[i]};
  const double sign[4] = {1, -1, -1, 1};
  int free = 0;
  for (const PointKnot* v : vars) free += v->fixed ? 0 : 1;
  if (free == 0) return 0.0;
  for (int k = 0; k < 4; ++k)
    if (!vars[k]->fixed) vars[k]->value.y -= sign[k] * excess / free;
  return std::abs(g) - reach;
}

bool sameTimes(const std::vector<PointKnot>& a, const std::vector<PointKnot>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i].t_s - b[i].t_s) > 1e-12) return false;
  return true;
}

// A 1-D speed limit on the lips' vertical motion (lips on knots of their own).
double projectVertical(std::vector<PointKnot>& ks, size_t i, double maxRate) {
  const double reach = maxRate * (ks[i + 1].t_s - ks[i].t_s) / kHermitePeak;
  const double dy = ks[i + 1].value.y - ks[i].value.y;
  if (std::abs(dy) <= reach + kTolerance_mm) return 0.0;
  return split(ks[i], ks[i + 1], glm::dvec3(0, (std::abs(dy) - reach) * (dy > 0 ? 1 : -1), 0))
             ? std::abs(dy) - reach
             : 0.0;
}

// The limits as constraints on knot pairs: kind 0..3 a point's speed, 4 the
// aperture (P1 and P3 on shared knots), 5/6 P1's/P3's vertical speed (on knots of their own).
struct Limit {
  int kind;
  size_t pair;
};

// Step 3: projections onto every limit in turn until none is exceeded, from a
// work list: a projection that moved knots puts the limits on the pairs next
// to them back on the list, so a point only moves where a limit binds and
// the work stays near the binding limits (each limit is a convex set of the
// knot values: the projections converge to values that satisfy all of them).
void undershoot(PointKnots& pts, const ArticulationLimits& l) {
  for (auto& ks : pts)
    for (auto& k : ks) k.value = k.target;
  const bool joint = sameTimes(pts[P1], pts[P3]);
  size_t pairs = 0;
  for (const auto& ks : pts) pairs = std::max(pairs, ks.size());
  std::vector<char> queued(7 * pairs, 0);
  std::deque<Limit> work;
  auto push = [&](int kind, long pair) {
    const size_t count = kind < 4 ? pts[static_cast<size_t>(kind)].size()
                                  : pts[kind == 6 ? P3 : P1].size();  // knots of the pair's point(s)
    if (pair < 0 || static_cast<size_t>(pair) + 1 >= count) return;
    if (kind == 4 && !joint) return;
    if ((kind == 5 || kind == 6) && joint) return;
    char& q = queued[static_cast<size_t>(kind) * pairs + static_cast<size_t>(pair)];
    if (!q) q = 1, work.push_back({kind, static_cast<size_t>(pair)});
  };
  for (int kind = 0; kind < 7; ++kind)
    for (size_t i = 0; i < pairs; ++i) push(kind, static_cast<long>(i));
  const size_t budget = 400 * work.size() + 1000;
  for (size_t step = 0; step < budget && !work.empty(); ++step) {
    const Limit c = work.front();
    work.pop_front();
    queued[static_cast<size_t>(c.kind) * pairs + c.pair] = 0;
    double moved = 0;
    if (c.kind < 4)
      moved = projectSpeed(pts[static_cast<size_t>(c.kind)], c.pair,
                           l.maxSpeed_mm_s[static_cast<size_t>(c.kind)]);
    if (c.kind == 4) moved = projectAperture(pts[P1], pts[P3], c.pair, l.maxApertureSpeed_mm_s);
    if (c.kind >= 5)
      moved = projectVertical(pts[c.kind == 5 ? P1 : P3], c.pair, 0.5 * l.maxApertureSpeed_mm_s);
    if (moved <= kTolerance_mm) continue;
    // The limits sharing a knot with this pair.
    const long i = static_cast<long>(c.pair);
    std::vector<int> kinds;
    if (c.kind < 4) kinds = {c.kind};
    if (c.kind == 4) kinds = {P1, P3};
    if (c.kind >= 5) kinds = {c.kind == 5 ? P1 : P3};
    if (c.kind != 4 && (c.kind == P1 || c.kind == P3 || c.kind >= 5)) kinds.push_back(4);
    if (c.kind == P1 || c.kind == P3) kinds.push_back(c.kind == P1 ? 5 : 6);
    if (c.kind >= 5) kinds.push_back(c.kind == 5 ? P1 : P3);
    if (c.kind == 4) kinds.push_back(4);
    for (int k : kinds)
      for (long j = i - 1; j <= i + 1; ++j)
        if (k != c.kind || j != i) push(k, j);
  }
}

// Eq. 1 on one point's knots at t (the end values outside them).
glm::dvec3 valueAt(const std::vector<PointKnot>& ks, double t) {
  if (t <= ks.front().t_s) return ks.front().value;
  if (t >= ks.back().t_s) return ks.back().value;
  const auto it =
      std::upper_bound(ks.begin(), ks.end(), t, [](double x, const PointKnot& k) { return x < k.t_s; });
  const PointKnot& R = *it;
  const PointKnot& L = *(it - 1);
  const double s = (t - L.t_s) / (R.t_s - L.t_s);
  return L.value + (R.value - L.value) * (s * s * (3 - 2 * s));
}

double apertureAt(const PointKnots& pts, double t, double restGap) {
  return restGap + valueAt(pts[P1], t).y - valueAt(pts[P3], t).y;
}

// Moves the lips' knot of `segment` with `role` to t_s (the chin and the
// corners keep theirs on the acoustic boundary).
// The index of the knot of `segment` with `role` in a point's knots (their
// segment indices never decrease along the list), or ks.size().
size_t knotIndex(const std::vector<PointKnot>& ks, size_t segment, Role role) {
  auto it = std::lower_bound(ks.begin(), ks.end(), segment,
                             [](const PointKnot& k, size_t seg) { return k.segment < seg; });
  for (; it != ks.end() && it->segment == segment; ++it)
    if (it->role == role) return static_cast<size_t>(it - ks.begin());
  return ks.size();
}

void moveKnots(PointKnots& pts, size_t segment, Role role, double t_s) {
  for (int p : {P1, P3}) {
    auto& ks = pts[static_cast<size_t>(p)];
    if (const size_t i = knotIndex(ks, segment, role); i < ks.size()) ks[i].t_s = t_s, ks[i].moved = true;
  }
}

const PointKnot* lipKnot(const PointKnots& pts, size_t segment, Role role, size_t& index) {
  index = knotIndex(pts[P1], segment, role);
  return index < pts[P1].size() ? &pts[P1][index] : nullptr;
}

// Where the lips meet before `from_s` (searching back) or part after it
// (searching forward), to 0.1 ms; nullopt when they do not within `limit_s`.
std::optional<double> crossing(const PointKnots& pts, double from_s, double limit_s, double restGap) {
  const double step = from_s < limit_s ? 0.001 : -0.001;
  double inside = from_s;
  for (double t = from_s + step; step > 0 ? t <= limit_s : t >= limit_s; t += step) {
    if (apertureAt(pts, t, restGap) > 0) {
      double a = inside, b = t;  // a touching, b apart
      for (int k = 0; k < 14; ++k) {
        const double m = 0.5 * (a + b);
        (apertureAt(pts, m, restGap) > 0 ? b : a) = m;
      }
      return 0.5 * (a + b);
    }
    inside = t;
  }
  return std::nullopt;
}

// Step 4 for one bilabial segment: moves its onset (release) knot by how early
// (late) the lips meet (part) relative to the acoustic boundary. Returns the
// larger remaining error, seconds.
double retimeContact(PointKnots& pts, const VisemeTrack& track, size_t segment, const TrajectoryOptions& o,
                     const ArticulationLimits& l) {
  const VisemeSegment& s = track[segment];
  size_t on = 0, off = 0;
  const PointKnot* onset = lipKnot(pts, segment, Role::ContactOnset, on);
  const PointKnot* release = lipKnot(pts, segment, Role::ContactRelease, off);
  if (!onset || !release) return 0.0;
  const auto& up = pts[P1];
  double worst = 0;
  // The lips meet and part within kSearch_s of the knots (a contact lasting longer began at rest).
  const double t0 = std::max(up.front().t_s, onset->t_s - kSearch_s),
               t1 = std::min(up.back().t_s, release->t_s + kSearch_s);
  if (const auto meet = crossing(pts, onset->t_s, t0, o.restLipGap_mm); meet && on > 0) {
    const double error = *meet - (s.start_s + l.contactOnsetOffset_s);  // < 0: the lips meet early
    const double t =
        std::clamp(onset->t_s - error, up[on - 1].t_s + kMinKnotGap_s, release->t_s - kMinHold_s);
    worst = std::max(worst, std::abs(error));
    moveKnots(pts, segment, Role::ContactOnset, t);
  }
  if (const auto part = crossing(pts, release->t_s, t1, o.restLipGap_mm); part && off + 1 < up.size()) {
    const double error = *part - (s.end_s + l.contactReleaseOffset_s);  // > 0: the lips part late
    const double t =
        std::clamp(release->t_s - error, up[off - 1].t_s + kMinHold_s, up[off + 1].t_s - kMinKnotGap_s);
    worst = std::max(worst, std::abs(error));
    moveKnots(pts, segment, Role::ContactRelease, t);
  }
  return worst;
}

}  // namespace

FiducialTrajectory physiologicalTrajectory(const VisemeTrack& track, const TrajectoryOptions& o) {
  const ArticulationLimits& l = o.limits ? *o.limits : ArticulationLimits::builtin();
  PointKnots pts;
  for (int p = 0; p < visemes::kFiducialCount; ++p) {
    const std::vector<PointKnot> speech = speechKnots(track, p, l);
    if (speech.empty()) return FiducialTrajectory{};
    pts[static_cast<size_t>(p)] = withRest(track, speech, o);
  }
  undershoot(pts, l);
  for (int round = 0; round < kContactRounds; ++round) {
    double worst = 0;
    for (size_t i = 0; i < track.size(); ++i)
      if (isContact(track[i]) && track[i].contact == Contact::Bilabial)
        worst = std::max(worst, retimeContact(pts, track, i, o, l));
    if (worst < kContactTolerance_s) break;
    undershoot(pts, l);
  }
  return FiducialTrajectory(std::move(pts));
}

}  // namespace fala::motion
