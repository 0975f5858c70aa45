#include "synthetic_tracks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "fala/core/random.h"

namespace fala::test {
namespace {

// The point-to-point minimum-jerk movement between two targets (Hogan 1984;
// Flash & Hogan 1985): x = L + (R − L)·(10τ³ − 15τ⁴ + 6τ⁵), zero velocity and
// acceleration at both ends. (Leaving the accelerations at the targets free for
// the jerk optimum over the whole path makes it ring between close targets,
// overshooting by several mm, so every segment is one such movement.)
double minimumJerk(double u) {
  const double u3 = u * u * u;
  return u3 * (10 - 15 * u + 6 * u * u);
}

struct Knot {
  double t;
  std::array<double, 12> x;
  bool rest;  // a rest knot (in a pause)
};

double gauss(SplitMix64& r) {  // Box–Muller
  const double u = r.openUniform(), v = r.uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
}

// Rest positions in the head frame (mm): upper lip, left corner, lower lip, chin.
constexpr std::array<double, 12> kRest = {0, -20, 95, 25, -30, 85, 0, -36, 92, 0, -75, 85};
// Helmet markers in the head frame (mm), rigid on the head.
constexpr std::array<std::array<double, 3>, 4> kMarkers = {
    {{-70, 60, -10}, {70, 60, -10}, {0, 115, 10}, {0, 70, 95}}};

struct Pose {
  std::array<double, 9> r;
  std::array<double, 3> t;
};

Pose headPose(double t, double ramp, const std::array<double, 12>& phase) {
  const double deg = std::numbers::pi / 180;
  const double a = ramp * 3 * deg * std::sin(2 * std::numbers::pi * 0.31 * t + phase[0]);
  const double b = ramp * 3 * deg * std::sin(2 * std::numbers::pi * 0.23 * t + phase[1]);
  const double c = ramp * 3 * deg * std::sin(2 * std::numbers::pi * 0.17 * t + phase[2]);
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c),
               sc = std::sin(c);
  // R = Rz(c) · Ry(b) · Rx(a)
  Pose p;
  p.r = {cc * cb,
         cc * sb * sa - sc * ca,
         cc * sb * ca + sc * sa,
         sc * cb,
         sc * sb * sa + cc * ca,
         sc * sb * ca - cc * sa,
         -sb,
         cb * sa,
         cb * ca};
  for (int i = 0; i < 3; ++i)
    p.t[i] = ramp * 5 * std::sin(2 * std::numbers::pi * (0.13 + 0.05 * i) * t + phase[3 + i]);
  return p;
}

}  // namespace

const KnownViseme& KnownSet::of(const std::string& group, const std::string& context) const {
  const std::string& name = contextViseme.at({group, context});
  for (const auto& v : visemes)
    if (v.name == name) return v;
  throw std::logic_error("no viseme " + name);
}

KnownSet knownVisemes() {
  KnownSet s;
  // Targets chosen so that every point moves between any two neighbours (so
  // each has a zero-velocity instant to find) and the clusters of a group lie
  // several mm apart. Instants differ per point.
  s.visemes = {
      {"P_open",
       "p",
       {0, -1.0, 0.5, 1.0, -1.0, 0.0, 0, -1.0, 0.3, 0, -3.0, -1.0},
       {-0.30, -0.25, -0.30, -0.20}},
      {"P_round",
       "p",
       {0, -0.8, 3.5, -4.0, -0.6, 2.5, 0, -0.8, 2.5, 0, -2.5, -0.9},
       {-0.30, -0.25, -0.30, -0.20}},
      {"T_front", "t", {0, 2.5, 1.5, 3.0, 1.0, 0.5, 0, -6.0, 0.5, 0, -2.0, 0.5}, {0.30, 0.35, 0.25, 0.30}},
      {"T_open",
       "t",
       {0, 3.0, -1.0, -1.5, -3.5, -1.0, 0, -9.0, -2.5, 0, -7.0, -2.5},
       {0.30, 0.35, 0.25, 0.30}},
      {"T_round", "t", {0, 2.5, 5.0, -6.0, 0.5, 4.0, 0, -5.0, 4.5, 0, -1.5, 0.5}, {0.30, 0.35, 0.25, 0.30}},
      {"S", "s", {0, 3.5, -2.0, 5.0, 2.0, -2.0, 0, -2.0, -2.0, 0, 0.5, 1.0}, {0.50, 0.45, 0.50, 0.55}},
      {"K_front",
       "k",
       {0, -2.0, -1.5, 1.5, -4.0, -1.5, 0, -4.5, -3.0, 0, -5.5, -3.0},
       {0.20, 0.25, 0.20, 0.30}},
      {"K_round",
       "k",
       {0, -2.5, 2.0, -5.5, -4.5, 1.5, 0, -4.0, 1.5, 0, -5.0, -3.0},
       {0.20, 0.25, 0.20, 0.30}},
      {"I", "i", {0, 1.5, -3.0, 7.0, 3.0, -3.0, 0, -3.0, -4.5, 0, -3.5, 2.0}, {0.50, 0.50, 0.50, 0.50}},
      {"A", "a", {0, 5.0, 1.0, 0.5, -7.0, 1.0, 0, -14.0, -1.0, 0, -12.0, -4.5}, {0.50, 0.45, 0.55, 0.50}},
      {"U", "u", {0, 0.0, 7.0, -9.0, 2.5, 6.5, 0, -2.0, 7.0, 0, -1.0, 3.0}, {0.50, 0.50, 0.45, 0.50}},
      {"Ih", "ɪ", {0, 1.0, -2.5, 5.5, 2.0, -2.5, 0, -2.5, -3.5, 0, -3.0, 1.5}, {0.45, 0.45, 0.45, 0.45}},
      {"Ah", "ɐ", {0, 4.0, 0.5, 0.0, -5.5, 0.5, 0, -10.0, -1.0, 0, -9.0, -3.5}, {0.45, 0.40, 0.45, 0.45}},
      {"Uh", "ʊ", {0, 0.5, 5.5, -7.0, 2.0, 5.0, 0, -2.0, 5.5, 0, -1.5, 2.5}, {0.45, 0.45, 0.40, 0.45}},
  };
  const std::vector<std::string> keys = {"#_i", "#_a", "#_u", "i_ɪ", "i_ɐ", "i_ʊ",
                                         "a_ɪ", "a_ɐ", "a_ʊ", "u_ɪ", "u_ɐ", "u_ʊ"};
  for (const auto& k : keys) {
    const bool round = k.find('u') != std::string::npos || k.find("ʊ") != std::string::npos;
    const bool front = k.find('i') != std::string::npos || k.find("ɪ") != std::string::npos;
    s.contextViseme[{"p", k}] = k.find('u') != std::string::npos ? "P_round" : "P_open";
    s.contextViseme[{"t", k}] = round ? "T_round" : front ? "T_front" : "T_open";
    s.contextViseme[{"s", k}] = "S";
    s.contextViseme[{"k", k}] = round ? "K_round" : "K_front";
  }
  return s;
}

double writeSyntheticCorpus(const std::filesystem::path& dir, const KnownSet& set, const SynthOptions& o) {
  SplitMix64 rng(o.seed);
  const char* consonants[] = {"p", "t", "s", "k"};
  const char* v1s[] = {"i", "a", "u"};
  const char* v2s[] = {"ɪ", "ɐ", "ʊ"};
  auto vowel = [&](const std::string& v) -> const KnownViseme& {
    for (const auto& k : set.visemes)
      if (k.group == v) return k;
    throw std::logic_error("no vowel " + v);
  };
  double total = 0;
  for (int rep = 0; rep < o.repetitions; ++rep) {
    struct Seg {
      std::string label;
      double start, end;
      const KnownViseme* v;
    };
    std::vector<Seg> segs;
    double t = 0;
    auto add = [&](const std::string& label, double d, const KnownViseme* v) {
      segs.push_back({label, t, t + d, v});
      t += d;
    };
    add("sil", 0.5, nullptr);
    std::vector<std::array<int, 3>> logatomes;
    do {
      for (int c = 0; c < 4; ++c)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) logatomes.push_back({c, a, b});
    } while (o.minDuration_s > 0 && logatomes.size() * 1.0 < o.minDuration_s);
    for (size_t i = logatomes.size(); i > 1; --i) std::swap(logatomes[i - 1], logatomes[rng.below(i)]);
    for (const auto& [c, a, b] : logatomes) {
      const std::string cs = consonants[c];
      auto dur = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
      add(cs, dur(0.09, 0.13), &set.of(cs, std::string("#_") + v1s[a]));
      add(v1s[a], dur(0.15, 0.21), &vowel(v1s[a]));
      add(cs, dur(0.09, 0.13), &set.of(cs, std::string(v1s[a]) + "_" + v2s[b]));
      add(v2s[b], dur(0.12, 0.17), &vowel(v2s[b]));
      add("sil", dur(0.40, 0.50), nullptr);
    }
    // Knots per point: each segment's target at its own instant; rest in pauses.
    std::array<std::vector<Knot>, 4> knots;
    for (int p = 0; p < 4; ++p) {
      knots[p].push_back({0.0, {}, true});
      for (const Seg& s : segs) {
        if (!s.v) {
          const double at = s.start == 0 ? 0.35 : 0.5 * (s.start + s.end);
          knots[p].push_back({at, {}, true});
          continue;
        }
        Knot k{s.start + s.v->instants[p] * (s.end - s.start), {}, false};
        k.x = s.v->target;
        knots[p].push_back(k);
      }
      knots[p].push_back({t, {}, true});
    }
    std::array<double, 12> phase{};
    for (double& ph : phase) ph = 2 * std::numbers::pi * rng.uniform();
    const std::string base = "rec" + std::to_string(rep + 1);
    std::ofstream csv(dir / (base + ".csv"));
    csv << "t_s";
    for (int p = 1; p <= 4; ++p) csv << ",P" << p << "_x,P" << p << "_y,P" << p << "_z";
    if (o.headMotion)
      for (int m = 1; m <= 4; ++m) csv << ",R" << m << "_x,R" << m << "_y,R" << m << "_z";
    csv << "\n";
    const long n = static_cast<long>(std::floor(t * o.rate_hz));
    std::array<size_t, 4> seg{};
    char buf[64];
    for (long k = 0; k <= n; ++k) {
      const double ts = k / o.rate_hz;
      const double ramp = std::clamp((ts - 0.5) / 1.0, 0.0, 1.0);
      const Pose pose =
          o.headMotion ? headPose(ts, ramp * ramp * (3 - 2 * ramp), phase) : headPose(0, 0, phase);
      std::snprintf(buf, sizeof buf, "%.6f", ts);
      csv << buf;
      auto emit = [&](std::array<double, 3> h) {
        for (int i = 0; i < 3; ++i) {
          const double v = pose.r[3 * i] * h[0] + pose.r[3 * i + 1] * h[1] + pose.r[3 * i + 2] * h[2] +
                           pose.t[i] + o.noise_mm * gauss(rng);
          std::snprintf(buf, sizeof buf, ",%.4f", v);
          csv << buf;
        }
      };
      for (int p = 0; p < 4; ++p) {
        auto& kn = knots[p];
        while (seg[p] + 2 < kn.size() && kn[seg[p] + 1].t <= ts) ++seg[p];
        const Knot& L = kn[seg[p]];
        const Knot& R = kn[seg[p] + 1];
        const double d = R.t - L.t, u = std::clamp((ts - L.t) / d, 0.0, 1.0);
        std::array<double, 3> h{};
        for (int c = 0; c < 3; ++c) {
          const double dx = R.x[3 * p + c] - L.x[3 * p + c];
          h[c] = kRest[3 * p + c] + L.x[3 * p + c] + dx * minimumJerk(u);
        }
        emit(h);
      }
      if (o.headMotion)
        for (const auto& m : kMarkers) emit(m);
      csv << "\n";
    }
    std::ofstream lab(dir / (base + ".lab"));
    for (const Seg& s : segs) {
      std::snprintf(buf, sizeof buf, "%.6f %.6f ", s.start, std::min(s.end, n / o.rate_hz));
      lab << buf << s.label << "\n";
    }
    total += t;
  }
  return total;
}

}  // namespace fala::test
