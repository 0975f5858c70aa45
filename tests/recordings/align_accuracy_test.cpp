// The aligner on speech of other espeak-ng voices, rates and pitches than
// the reference: their phoneme events are the true boundaries.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/recordings/align_dtw.h"
#include "fala/recordings/onset.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/tts.h"

#include "support/test_support.h"

namespace fala::recordings {
namespace {

const stimuli::Protocol& demo() {
  static const stimuli::Protocol p = stimuli::loadProtocol(test::sourceDir() / "protocols" / "demo.toml");
  return p;
}

std::vector<double> mono(const media::AudioBuffer& a) {
  return a.mono();
}

// Boundaries of the spoken phones: each one's start, and the last one's end.
std::vector<double> boundaries(const phonetics::Transcription& t) {
  std::vector<double> out;
  for (const auto& p : t.phones)
    if (!p.isPause()) out.push_back(p.start_s);
  for (auto it = t.phones.rbegin(); it != t.phones.rend(); ++it)
    if (!it->isPause()) {
      out.push_back(it->end_s);
      break;
    }
  return out;
}

struct Voice {
  std::string variant;
  int rate_wpm;
  int pitch;
  int takeRate = 22050;   ///< the take resampled to this rate (a camera's 48 kHz, a 16 kHz recorder)
  double noise_db = -60;  ///< white Gaussian noise level, dBFS RMS
};

// Linear interpolation: enough to test rate independence (the features stop at 7.5 kHz).
std::vector<double> resample(const std::vector<double>& x, int from, int to) {
  if (from == to) return x;
  std::vector<double> out(static_cast<size_t>(static_cast<double>(x.size()) * to / from));
  for (size_t n = 0; n < out.size(); ++n) {
    const double at = static_cast<double>(n) * from / to;
    const auto k = static_cast<size_t>(at);
    const double f = at - static_cast<double>(k);
    out[n] = k + 1 < x.size() ? (1 - f) * x[k] + f * x[k + 1] : x.back();
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double x = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(x));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (x - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

TEST(AlignAccuracy, OtherVoicesRatesAndPitchesWithinTwentyAndFortyMs) {
  const stimuli::Protocol& p = demo();
  // The reference is pt-br at 175 wpm, pitch 50, no variant, 22050 Hz.
  const std::vector<Voice> voices = {{"", 130, 50},          {"", 230, 50},
                                     {"", 175, 20},          {"", 175, 85},
                                     {"f2", 175, 50},        {"m3", 160, 40},
                                     {"f4", 200, 60},        {"m1", 150, 50, 48000},
                                     {"f3", 190, 70, 16000}, {"m2", 175, 50, 22050, -45}};
  std::mt19937_64 rng(7);
  std::vector<double> errors_ms;
  for (const Voice& v : voices) {
    std::vector<double> voiceErrors;
    for (const stimuli::Item& item : p.items) {
      const stimuli::SpokenPhrase ref = stimuli::speakPhrase(p.carrier, item, p.speech.tts);
      stimuli::TtsSettings other = p.speech.tts;
      other.variant = v.variant;
      other.rate_wpm = v.rate_wpm;
      other.pitch = v.pitch;
      const stimuli::SpokenPhrase truth = stimuli::speakPhrase(p.carrier, item, other);
      const int rate = v.takeRate;
      const double lead_s = 0.6;
      std::vector<double> take(static_cast<size_t>(lead_s * rate), 0.0);
      const std::vector<double> speech = resample(mono(truth.audio), truth.audio.sampleRate, rate);
      take.insert(take.end(), speech.begin(), speech.end());
      take.resize(take.size() + static_cast<size_t>(0.4 * rate), 0.0);
      std::normal_distribution<double> noise(0.0, std::pow(10.0, v.noise_db / 20));
      for (double& s : take) s = 0.7 * s + noise(rng);
      const TakeTiming timing = findTakeTiming(take, rate, item.id);
      const AlignResult r = alignToReference(mono(ref.audio), ref.audio.sampleRate, ref.transcription, take,
                                             rate, timing.speechStart_s, timing.speechEnd_s);
      const auto got = boundaries(r.transcription), want = boundaries(truth.transcription);
      ASSERT_EQ(got.size(), want.size());
      for (size_t k = 0; k < got.size(); ++k)
        voiceErrors.push_back(std::abs(got[k] - (want[k] + lead_s)) * 1000);
    }
    std::printf(
        "voice %-3s rate %3d pitch %2d, %5d Hz, noise %3.0f dBFS: median %.1f ms, 90 %% %.1f ms over %zu "
        "boundaries\n",
        v.variant.c_str(), v.rate_wpm, v.pitch, v.takeRate, v.noise_db, quantile(voiceErrors, 0.5),
        quantile(voiceErrors, 0.9), voiceErrors.size());
    errors_ms.insert(errors_ms.end(), voiceErrors.begin(), voiceErrors.end());
  }
  const double median = quantile(errors_ms, 0.5), p90 = quantile(errors_ms, 0.9);
  std::printf("all: median %.1f ms, 90 %% %.1f ms over %zu boundaries\n", median, p90, errors_ms.size());
  EXPECT_LE(median, 20.0);
  EXPECT_LE(p90, 40.0);
}

}  // namespace
}  // namespace fala::recordings

namespace fala::recordings {
namespace {

// The variant reaches espeak-ng as "<voice>+<variant>": anything but a plain name is refused first.
TEST(TtsVariant, OnlyPlainVariantNamesReachEspeak) {
  stimuli::TtsSettings s;
  s.variant = "../../etc/passwd";
  EXPECT_THROW(stimuli::synthesizeEspeak("[[a]]", s), InputError);
  s.variant = "f3";
  const stimuli::EspeakOutput female = stimuli::synthesizeEspeak("[[a]]", s);
  s.variant.clear();
  const stimuli::EspeakOutput plain = stimuli::synthesizeEspeak("[[a]]", s);
  EXPECT_NE(female.samples, plain.samples);  // the variant is heard
}

}  // namespace
}  // namespace fala::recordings
