// MFCCs (mfcc.h): our own radix-2 FFT, mel filter bank and DCT-II.
#include "fala/recordings/mfcc.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fala::recordings {
namespace {

double hzToMel(double hz) {
  return 2595.0 * std::log10(1.0 + hz / 700.0);
}
double melToHz(double mel) {
  return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0);
}

size_t nextPowerOfTwo(size_t n) {
  size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

// weights[f][bin]: triangular filter f over FFT bins (bin b is b · rate / size Hz).
std::vector<std::vector<double>> melBank(const MfccOptions& o, int rate, size_t size) {
  const double lo = hzToMel(o.low_hz), hi = hzToMel(o.high_hz);
  std::vector<double> edges_hz(static_cast<size_t>(o.filters) + 2);
  for (size_t i = 0; i < edges_hz.size(); ++i)
    edges_hz[i] =
        o.warp * melToHz(lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(o.filters + 1));
  const size_t bins = size / 2 + 1;
  std::vector<std::vector<double>> bank(static_cast<size_t>(o.filters), std::vector<double>(bins, 0.0));
  for (size_t f = 0; f < bank.size(); ++f) {
    const double a = edges_hz[f], c = edges_hz[f + 1], b = edges_hz[f + 2];
    for (size_t k = 0; k < bins; ++k) {
      const double hz = static_cast<double>(k) * rate / static_cast<double>(size);
      if (hz > a && hz < c)
        bank[f][k] = (hz - a) / (c - a);
      else if (hz >= c && hz < b)
        bank[f][k] = (b - hz) / (b - c);
    }
  }
  return bank;
}

}  // namespace

void fft(std::vector<double>& re, std::vector<double>& im) {
  const size_t n = re.size();
  if (n == 0 || (n & (n - 1)) != 0 || im.size() != n)
    throw std::invalid_argument("fft: size must be a power of two");
  for (size_t i = 1, j = 0; i < n; ++i) {  // bit-reversal permutation
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  // Twiddles e^(−2πik/n), k < n/2, computed once per size and thread.
  thread_local std::vector<double> cosTable, sinTable;
  if (cosTable.size() != n / 2) {
    cosTable.resize(n / 2);
    sinTable.resize(n / 2);
    for (size_t k = 0; k < n / 2; ++k) {
      cosTable[k] = std::cos(-2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n));
      sinTable[k] = std::sin(-2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n));
    }
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const size_t stride = n / len;
    for (size_t start = 0; start < n; start += len) {
      for (size_t k = 0; k < len / 2; ++k) {
        const double wr = cosTable[k * stride], wi = sinTable[k * stride];
        const size_t a = start + k, b = a + len / 2;
        const double xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
        re[b] = re[a] - xr;
        im[b] = im[a] - xi;
        re[a] += xr;
        im[a] += xi;
      }
    }
  }
}

Features mfcc(std::span<const double> samples, int sampleRate, const MfccOptions& o) {
  if (!(o.warp > 0) || sampleRate <= 2 * o.high_hz * o.warp)
    throw std::invalid_argument("mfcc: a sample rate of " + std::to_string(sampleRate) + " Hz cannot hold " +
                                std::to_string(o.high_hz * o.warp) + " Hz");
  if (!(o.window_s > 0) || !(o.hop_s > 0) || o.filters < 2 || o.coefficients < 1 ||
      o.coefficients >= o.filters || !(o.low_hz >= 0) || !(o.high_hz > o.low_hz))
    throw std::invalid_argument("mfcc: unusable options");
  const auto window = static_cast<size_t>(std::lround(o.window_s * sampleRate));
  const size_t size = nextPowerOfTwo(window);
  const auto bank = melBank(o, sampleRate, size);
  std::vector<std::pair<size_t, size_t>> ranges;  // each filter's non-zero bins [first, last)
  for (const auto& weights : bank) {
    size_t first = 0, last = 0;
    for (size_t k = 0; k < weights.size(); ++k)
      if (weights[k] > 0) {
        if (last == 0) first = k;
        last = k + 1;
      }
    ranges.emplace_back(first, last);
  }
  std::vector<double> hamming(window);
  for (size_t n = 0; n < window; ++n)
    hamming[n] = 0.54 - 0.46 * std::cos(2.0 * std::numbers::pi * static_cast<double>(n) /
                                        static_cast<double>(window - 1));
  Features out;
  out.hop_s = o.hop_s;
  const double duration_s = static_cast<double>(samples.size()) / sampleRate;
  const auto count = static_cast<size_t>(std::floor(duration_s / o.hop_s)) + 1;
  std::vector<double> re(size), im(size), logEnergy(bank.size());
  for (size_t t = 0; t < count; ++t) {
    // Frame t is centred on t · hop_s: it starts half a window earlier (zeros outside the signal).
    const auto first = static_cast<int64_t>(std::lround(static_cast<double>(t) * o.hop_s * sampleRate)) -
                       static_cast<int64_t>(window / 2);
    std::fill(re.begin(), re.end(), 0.0);
    std::fill(im.begin(), im.end(), 0.0);
    for (size_t n = 0; n < window; ++n) {
      const int64_t at = first + static_cast<int64_t>(n);
      if (at < 0 || at >= static_cast<int64_t>(samples.size())) continue;
      const double previous = at > 0 ? samples[static_cast<size_t>(at - 1)] : 0.0;
      re[n] = (samples[static_cast<size_t>(at)] - 0.97 * previous) * hamming[n];
    }
    fft(re, im);
    for (size_t f = 0; f < bank.size(); ++f) {
      double e = 0;
      for (size_t k = ranges[f].first; k < ranges[f].second; ++k)
        e += bank[f][k] * (re[k] * re[k] + im[k] * im[k]);
      logEnergy[f] = std::log(std::max(e, 1e-10));
    }
    std::vector<double> c(static_cast<size_t>(o.coefficients));
    const auto filters = static_cast<double>(bank.size());
    for (size_t i = 0; i < c.size(); ++i) {
      double sum = 0;
      for (size_t f = 0; f < bank.size(); ++f)
        sum += logEnergy[f] * std::cos(std::numbers::pi * static_cast<double>(i + 1) *
                                       (static_cast<double>(f) + 0.5) / filters);
      c[i] = sum;
    }
    out.frames.push_back(std::move(c));
  }
  return out;
}

void normalizeAndAddDeltas(Features& features) {
  auto& frames = features.frames;
  if (frames.empty()) return;
  const size_t dims = frames.front().size();
  const auto count = static_cast<double>(frames.size());
  for (size_t d = 0; d < dims; ++d) {
    double mean = 0, square = 0;
    for (const auto& f : frames) mean += f[d];
    mean /= count;
    for (const auto& f : frames) square += (f[d] - mean) * (f[d] - mean);
    const double sd = std::sqrt(square / count);
    for (auto& f : frames) f[d] = sd > 0 ? (f[d] - mean) / sd : 0.0;
  }
  const auto last = static_cast<int64_t>(frames.size()) - 1;
  std::vector<std::vector<double>> deltas(frames.size(), std::vector<double>(dims, 0.0));
  for (int64_t t = 0; t <= last; ++t) {
    for (size_t d = 0; d < dims; ++d) {
      double sum = 0;
      for (int64_t k = 1; k <= 2; ++k) {
        const auto ahead = static_cast<size_t>(std::min(t + k, last));
        const auto behind = static_cast<size_t>(std::max<int64_t>(t - k, 0));
        sum += static_cast<double>(k) * (frames[ahead][d] - frames[behind][d]);
      }
      deltas[static_cast<size_t>(t)][d] = sum / 10.0;  // Σ k² over k = 1, 2, twice
    }
  }
  for (size_t t = 0; t < frames.size(); ++t)
    frames[t].insert(frames[t].end(), deltas[t].begin(), deltas[t].end());
}

}  // namespace fala::recordings
