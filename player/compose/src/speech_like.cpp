#include "fala/compose/speech_like.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "fala/phonetics/inventory.h"

namespace fala::compose {
namespace {
using phonetics::PhoneInfo;

// Rough formant frequencies (Hz) by vowel height and backness, after the
// adult-male averages of Peterson & Barney (1952); only the shape of the
// spectrum matters here, not the values.
double firstFormant_hz(phonetics::Height h) {
  switch (h) {
    case phonetics::Height::Close:
      return 300;
    case phonetics::Height::NearClose:
      return 380;
    case phonetics::Height::CloseMid:
      return 450;
    case phonetics::Height::OpenMid:
      return 600;
    case phonetics::Height::NearOpen:
      return 700;
    case phonetics::Height::Open:
      return 780;
    default:
      return 500;
  }
}
double secondFormant_hz(phonetics::Backness b, bool rounded) {
  const double f = b == phonetics::Backness::Front ? 2100 : b == phonetics::Backness::Back ? 950 : 1400;
  return rounded ? f * 0.85 : f;
}

// A resonance's gain at frequency f: a Lorentzian of half-width bw.
double resonance(double f, double centre, double bw) {
  return 1.0 / (1.0 + std::pow((f - centre) / bw, 2));
}

// What one phone sounds like, as the parameters of the generator.
struct Voice {
  double voiced = 0;       ///< amplitude of the harmonic source
  double noise = 0;        ///< amplitude of the noise source
  bool burstOnly = false;  ///< plosive: noise only in the burst at the end
  double f1 = 500, f2 = 1500;
};

Voice voiceOf(const PhoneInfo* info) {
  Voice v;
  if (!info || info->cls == phonetics::PhoneClass::Pause) return v;
  if (info->cls == phonetics::PhoneClass::Vowel || info->cls == phonetics::PhoneClass::Glide) {
    v.voiced = info->cls == phonetics::PhoneClass::Vowel ? 1.0 : 0.7;
    v.f1 = firstFormant_hz(info->height);
    v.f2 = secondFormant_hz(info->backness, info->rounded);
    if (info->nasal) v.voiced *= 0.8;
    return v;
  }
  switch (info->manner) {
    case phonetics::Manner::Plosive:
      v.burstOnly = true;
      v.noise = 0.35;
      v.voiced = info->voiced ? 0.12 : 0.0;  // voice bar during a voiced closure
      v.f1 = 250;
      v.f2 = 800;
      break;
    case phonetics::Manner::Fricative:
    case phonetics::Manner::Affricate:
      v.noise = info->voiced ? 0.15 : 0.25;
      v.voiced = info->voiced ? 0.3 : 0.0;
      v.f1 = 250;
      v.f2 = 1500;
      break;
    default:  // nasals, laterals, taps, trills, approximants: weaker voicing
      v.voiced = 0.45;
      v.f1 = 280;
      v.f2 = 1200;
      break;
  }
  return v;
}

// Deterministic white noise in [-1, 1) as a pure function of the sample index
// (SplitMix64's finaliser), so no generator state runs across phones.
double noiseAt(int64_t n) {
  uint64_t z = static_cast<uint64_t>(n) + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / static_cast<double>(1ull << 52) - 1.0;
}

// Harmonic source shaped by two formants, normalised so its peak stays below 1.
double harmonics(double phase_rad, double f0, double f1, double f2, double nyquist) {
  double sum = 0, weights = 0;
  for (int h = 1; h * f0 < std::min(4000.0, nyquist); ++h) {
    const double f = h * f0;
    const double g = (resonance(f, f1, 80) + 0.6 * resonance(f, f2, 120) + 0.05) / h;
    sum += g * std::sin(h * phase_rad);
    weights += g;
  }
  return weights > 0 ? sum / weights : 0.0;
}

}  // namespace

media::AudioBuffer speechLike(const phonetics::Transcription& t, const SpeechLikeOptions& o) {
  const double rate = o.sampleRate;
  const int64_t total = std::llround(t.end_s() * rate);
  std::vector<double> out(static_cast<size_t>(std::max<int64_t>(total, 0)), 0.0);
  const double duration = std::max(t.end_s(), 1e-9);
  const auto& inventory = phonetics::Inventory::brazilianPortuguese();
  for (const phonetics::Phone& phone : t.phones) {
    const Voice v = voiceOf(phone.isPause() ? nullptr : inventory.lookup(phone.ipa));
    const int64_t a = std::llround(phone.start_s * rate);
    const int64_t b = std::min<int64_t>(std::llround(phone.end_s * rate), total);
    const double ramp = std::min(o.edgeRamp_s * rate, 0.5 * static_cast<double>(b - a));
    const double burstStart = static_cast<double>(b) - 0.015 * rate;
    for (int64_t n = a; n < b; ++n) {
      const double ts = n / rate;
      // Pitch falls linearly over the utterance; the phase is its closed-form
      // integral, so it is continuous across phones and never accumulated.
      const double f0 = o.f0Start_hz + (o.f0End_hz - o.f0Start_hz) * ts / duration;
      const double phase =
          2 * std::numbers::pi * (o.f0Start_hz * ts + (o.f0End_hz - o.f0Start_hz) * ts * ts / (2 * duration));
      double s = v.voiced * harmonics(phase, f0, v.f1, v.f2, rate / 2);
      if (v.noise > 0 && (!v.burstOnly || static_cast<double>(n) >= burstStart)) s += v.noise * noiseAt(n);
      const double edge = std::min(static_cast<double>(n - a) + 0.5, static_cast<double>(b - n) - 0.5);
      const double w = ramp > 0 && edge < ramp ? 0.5 - 0.5 * std::cos(std::numbers::pi * edge / ramp) : 1.0;
      out[static_cast<size_t>(n)] = std::clamp(o.peak * w * s, -1.0, 1.0);
    }
  }
  return media::fromDouble(out, o.sampleRate, 1, media::SampleEncoding::Pcm16);
}

}  // namespace fala::compose
