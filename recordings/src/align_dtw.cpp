// DTW and the carrying of boundaries (align_dtw.h).
#include "fala/recordings/align_dtw.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fala/recordings/align_refine.h"

namespace fala::recordings {
namespace {

double distance(const std::vector<double>& x, const std::vector<double>& y) {
  double sum = 0;
  for (size_t k = 0; k < x.size(); ++k) sum += (x[k] - y[k]) * (x[k] - y[k]);
  return std::sqrt(sum);
}

// Samples [from, to) of x, clamped to the signal.
std::span<const double> excerpt(std::span<const double> x, int rate, double from_s, double to_s) {
  const auto a = std::clamp<int64_t>(std::lround(from_s * rate), 0, static_cast<int64_t>(x.size()));
  const auto b = std::clamp<int64_t>(std::lround(to_s * rate), a, static_cast<int64_t>(x.size()));
  return x.subspan(static_cast<size_t>(a), static_cast<size_t>(b - a));
}

}  // namespace

WarpPath dtw(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  const auto n = static_cast<int64_t>(a.size()), m = static_cast<int64_t>(b.size());
  if (n == 0 || m == 0) throw std::invalid_argument("dtw: empty sequence");
  if (n * m > kMaxDtwCells) throw std::invalid_argument("dtw: sequences too long");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> acc(static_cast<size_t>(n * m), kInf);
  std::vector<uint8_t> from(static_cast<size_t>(n * m), 0);  // 0 diagonal, 1 from i−1, 2 from j−1
  const auto at = [m](int64_t i, int64_t j) { return static_cast<size_t>(i * m + j); };
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t j = 0; j < m; ++j) {
      const double d = distance(a[static_cast<size_t>(i)], b[static_cast<size_t>(j)]);
      if (i == 0 && j == 0) {
        acc[0] = d;
        continue;
      }
      double best = kInf;
      uint8_t step = 0;
      if (i > 0 && j > 0 && acc[at(i - 1, j - 1)] + 2 * d < best)
        best = acc[at(i - 1, j - 1)] + 2 * d, step = 0;
      if (i > 0 && acc[at(i - 1, j)] + d < best) best = acc[at(i - 1, j)] + d, step = 1;
      if (j > 0 && acc[at(i, j - 1)] + d < best) best = acc[at(i, j - 1)] + d, step = 2;
      acc[at(i, j)] = best;
      from[at(i, j)] = step;
    }
  }
  WarpPath path;
  path.cost = acc[at(n - 1, m - 1)] / static_cast<double>(n + m);
  for (int64_t i = n - 1, j = m - 1;;) {
    path.steps.emplace_back(static_cast<int32_t>(i), static_cast<int32_t>(j));
    if (i == 0 && j == 0) break;
    const uint8_t step = from[at(i, j)];
    if (step == 0) {
      --i;
      --j;
    } else if (step == 1) {
      --i;
    } else {
      --j;
    }
  }
  std::reverse(path.steps.begin(), path.steps.end());
  return path;
}

double mapTime(const WarpPath& path, double a_s, double hop_s) {
  // mean matched b frame for every a frame
  const int32_t last = path.steps.back().first;
  std::vector<double> sum(static_cast<size_t>(last) + 1, 0.0), count(sum.size(), 0.0);
  for (const auto& [i, j] : path.steps) {
    sum[static_cast<size_t>(i)] += j;
    count[static_cast<size_t>(i)] += 1;
  }
  const double x = std::clamp(a_s / hop_s, 0.0, static_cast<double>(last));
  const auto lo = static_cast<size_t>(std::floor(x));
  const size_t hi = std::min(lo + 1, sum.size() - 1);
  const double f = x - static_cast<double>(lo);
  const double b = (1 - f) * sum[lo] / count[lo] + f * sum[hi] / count[hi];
  return b * hop_s;
}

AlignResult alignToReference(std::span<const double> reference, int referenceRate,
                             const phonetics::Transcription& text, std::span<const double> take, int takeRate,
                             double speechStart_s, double speechEnd_s, const AlignOptions& o) {
  // The reference's segments from its first to its last spoken phone (pauses between words kept).
  std::vector<size_t> spoken;
  for (size_t k = 0; k < text.phones.size(); ++k)
    if (!text.phones[k].isPause()) spoken.push_back(k);
  if (spoken.empty()) throw std::invalid_argument("alignToReference: the reference has no phones");
  {
    const size_t first = spoken.front(), last = spoken.back();
    spoken.clear();
    for (size_t k = first; k <= last; ++k) spoken.push_back(k);
  }
  const double refFrom_s = std::max(0.0, text.phones[spoken.front()].start_s - o.margin_s);
  const double refTo_s = text.phones[spoken.back()].end_s + o.margin_s;
  const double takeFrom_s = std::max(0.0, speechStart_s - o.margin_s);
  const double takeTo_s = speechEnd_s + o.margin_s;
  // The reference with margin_s of quiet before and after its speech, as the
  // take's excerpt has: padded with zeros where espeak-ng's own silence is
  // shorter, then dithered (−80 dBFS, fixed seed) so that its silence is not
  // digital zero, which no microphone gives.
  const double refStart_s = text.phones[spoken.front()].start_s;
  const auto prePad =
      static_cast<size_t>(std::lround(std::max(0.0, o.margin_s - refStart_s) * referenceRate));
  const std::span<const double> refSpeech = excerpt(reference, referenceRate, refFrom_s, refTo_s);
  const double refAvailable_s = static_cast<double>(reference.size()) / referenceRate;
  const auto postPad =
      static_cast<size_t>(std::lround(std::max(0.0, refTo_s - refAvailable_s) * referenceRate));
  std::vector<double> padded(prePad, 0.0);
  padded.insert(padded.end(), refSpeech.begin(), refSpeech.end());
  padded.resize(padded.size() + postPad, 0.0);
  uint64_t state = 0x9E3779B97F4A7C15u;
  for (double& x : padded) {
    state = state * 6364136223846793005u + 1442695040888963407u;  // Knuth's MMIX LCG
    x += 1e-4 * (static_cast<double>(state >> 11) * 0x1.0p-53 * 2.0 - 1.0);
  }
  const double refOrigin_s =
      refFrom_s - static_cast<double>(prePad) / referenceRate;  // reference time of padded[0]
  Features ref = mfcc(padded, referenceRate, o.mfcc);
  normalizeAndAddDeltas(ref);
  const std::span<const double> takeExcerpt = excerpt(take, takeRate, takeFrom_s, takeTo_s);
  WarpPath path;
  double warp = 1.0;
  for (double w : o.warps.empty() ? std::vector<double>{1.0} : o.warps) {
    MfccOptions m = o.mfcc;
    m.warp = w;
    if (takeRate <= 2 * m.high_hz * w) continue;  // this rate cannot hold the warped filters
    Features rec = mfcc(takeExcerpt, takeRate, m);
    normalizeAndAddDeltas(rec);
    WarpPath candidate = dtw(ref.frames, rec.frames);
    if (path.steps.empty() || candidate.cost < path.cost) {
      path = std::move(candidate);
      warp = w;
    }
  }
  if (path.steps.empty()) throw std::invalid_argument("alignToReference: the take's sample rate is too low");
  // Boundaries: the start of every segment and the end of the last one.
  std::vector<double> boundaries;
  for (size_t k : spoken)
    boundaries.push_back(takeFrom_s + mapTime(path, text.phones[k].start_s - refOrigin_s, o.mfcc.hop_s));
  boundaries.push_back(takeFrom_s +
                       mapTime(path, text.phones[spoken.back()].end_s - refOrigin_s, o.mfcc.hop_s));
  if (o.refine) refineBoundaries(boundaries, take, takeRate, speechStart_s, speechEnd_s, o);
  const double takeEnd_s = static_cast<double>(take.size()) / takeRate;
  // Monotonic, each phone at least minPhone_s, inside the take.
  boundaries.front() = std::max(boundaries.front(), o.minPhone_s);
  for (size_t k = 1; k < boundaries.size(); ++k)
    boundaries[k] = std::max(boundaries[k], boundaries[k - 1] + o.minPhone_s);
  boundaries.back() = std::min(boundaries.back(), takeEnd_s - o.minPhone_s);
  for (size_t k = boundaries.size() - 1; k-- > 0;)
    boundaries[k] = std::min(boundaries[k], boundaries[k + 1] - o.minPhone_s);
  AlignResult result;
  result.cost = path.cost;
  result.warp = warp;
  auto& phones = result.transcription.phones;
  phones.push_back({phonetics::kPause, 0.0, boundaries.front()});
  for (size_t s = 0; s < spoken.size(); ++s) {
    phonetics::Phone p = text.phones[spoken[s]];
    p.start_s = boundaries[s];
    p.end_s = boundaries[s + 1];
    p.sourceLine = 0;
    phones.push_back(p);
  }
  phones.push_back({phonetics::kPause, boundaries.back(), takeEnd_s});
  // Words: each spans the phones whose reference times it spanned.
  for (const phonetics::Word& w : text.words) {
    size_t first = spoken.size(), last = 0;
    for (size_t s = 0; s < spoken.size(); ++s) {
      const phonetics::Phone& p = text.phones[spoken[s]];
      if (p.isPause()) continue;
      if (p.start_s >= w.start_s - 1e-9 && p.end_s <= w.end_s + 1e-9) {
        first = std::min(first, s);
        last = std::max(last, s);
      }
    }
    if (first == spoken.size()) continue;
    result.transcription.words.push_back({w.text, boundaries[first], boundaries[last + 1]});
  }
  return result;
}

}  // namespace fala::recordings
