// SNR over the logatome, ramps on the noise only, one global gain per set,
// and the logatome segment from a words tier.
#include "fala/stimuli/snr_mixer.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/stimuli/level_policy.h"
#include "fala/stimuli/logatome.h"
#include "fala/stimuli/noise.h"

namespace fala::stimuli {
namespace {

constexpr int kRate = 16000;

// A synthetic "Eu falo <logatome>": 1 s; carrier tones over [0.1, 0.5) s at
// amplitude 0.3, the logatome over [0.6, 0.9) s at amplitude 0.1, silence elsewhere.
struct Phrase {
  std::vector<double> speech;
  PhraseSegments segments;
};

Segment seg(double a_s, double b_s) {
  return {static_cast<int64_t>(a_s * kRate), static_cast<int64_t>(b_s * kRate), a_s, b_s};
}

Phrase phrase(double logatomeAmplitude = 0.1) {
  Phrase p;
  p.speech.assign(kRate, 0.0);
  p.segments.carrier = seg(0.1, 0.5);
  p.segments.logatome = seg(0.6, 0.9);
  for (int64_t n = 0; n < kRate; ++n) {
    const double t = static_cast<double>(n) / kRate;
    if (n >= p.segments.carrier.start && n < p.segments.carrier.end)
      p.speech[static_cast<size_t>(n)] = 0.3 * std::sin(2 * std::numbers::pi * 150 * t);
    if (n >= p.segments.logatome.start && n < p.segments.logatome.end)
      p.speech[static_cast<size_t>(n)] = logatomeAmplitude * (0.8 * std::sin(2 * std::numbers::pi * 220 * t) +
                                                              0.6 * std::sin(2 * std::numbers::pi * 660 * t));
  }
  return p;
}

MixInput input(const Phrase& p, double snr_db, uint64_t seed = 5) {
  MixInput in;
  in.speech = p.speech;
  in.sampleRate = kRate;
  in.segments = p.segments;
  in.targetSnr_db = snr_db;
  in.seed = seed;
  in.noise.leadIn_s = 0.25;
  in.noise.leadOut_s = 0.25;
  in.noise.ramp_s = 0.05;
  in.levels.policy = LevelPolicy::FixedNoise;
  in.levels.noiseRms_dbfs = -30;
  return in;
}

TEST(SnrMixer, MeasuredSnrEqualsTargetBeforeAndAfterQuantisation) {
  const Phrase p = phrase();
  for (double snr : {0.0, -6.0, -12.0, -18.0, -24.0}) {
    Mix mix = mixAtSnr(input(p, snr));
    EXPECT_NEAR(mix.record.measuredSnr_db, snr, 1e-6);
    // Independently of the record: speech and noise parts from the recorded gains.
    const auto& r = mix.record;
    const auto noise = uniformWhiteNoise(r.frames, r.seed);
    const auto w = raisedCosineEnvelope(r.frames, static_cast<int64_t>(0.05 * kRate));
    double ps = 0, pn = 0;
    for (int64_t n = r.logatome.start; n < r.logatome.end; ++n) {
      const double s = r.speechGain * p.speech[static_cast<size_t>(n - r.speechOffset)];
      const double e = r.noiseAmplitude * w[static_cast<size_t>(n)] * noise[static_cast<size_t>(n)];
      ps += s * s;
      pn += e * e;
    }
    EXPECT_NEAR(10 * std::log10(ps / pn), snr, 1e-6);
    media::AudioBuffer master = toMaster(mix, p.speech, MasterEncoding::Pcm24);
    EXPECT_EQ(master.encoding, media::SampleEncoding::Pcm24);
    EXPECT_NEAR(mix.record.masterSnr_db, snr, 0.05);
    // Re-measured from the 24-bit samples themselves.
    const auto q = master.toDouble();
    double pq = 0;
    for (int64_t n = r.logatome.start; n < r.logatome.end; ++n) {
      const double e =
          q[static_cast<size_t>(n)] - r.speechGain * p.speech[static_cast<size_t>(n - r.speechOffset)];
      pq += e * e;
    }
    EXPECT_NEAR(10 * std::log10(ps / pq), snr, 0.05);
  }
}

TEST(SnrMixer, FixedNoisePolicySetsTheNoiseLevel) {
  const Mix mix = mixAtSnr(input(phrase(), -12));
  EXPECT_NEAR(mix.record.noiseRms_dbfs, -30, 1e-9);
  EXPECT_NEAR(mix.record.speechRms_dbfs, -42, 1e-9);
}

TEST(SnrMixer, FixedSpeechPolicySetsTheSpeechLevel) {
  MixInput in = input(phrase(), -18);
  in.levels.policy = LevelPolicy::FixedSpeech;
  in.levels.speechRms_dbfs = -35;
  const Mix mix = mixAtSnr(in);
  EXPECT_NEAR(mix.record.speechRms_dbfs, -35, 1e-9);
  EXPECT_NEAR(mix.record.noiseRms_dbfs, -17, 1e-9);
  EXPECT_NEAR(mix.record.measuredSnr_db, -18, 1e-9);
}

TEST(SnrMixer, CarrierSnrReflectsTheCarriersLevel) {
  // Carrier RMS 0.3/√2, logatome RMS 0.1·√(0.8²+0.6²)/√2 = 0.1/√2: +9.54 dB more
  // speech over the carrier, with the same noise power in expectation (its
  // sample power over 6400 samples has a relative sd of 1.1 %, ±0.05 dB per sd).
  const Mix mix = mixAtSnr(input(phrase(), -6));
  EXPECT_NEAR(mix.record.carrierSnr_db - mix.record.measuredSnr_db, 20 * std::log10(3.0), 0.25);
}

TEST(SnrMixer, RampsAreOnTheNoiseOnlyAndSpeechIsUnchanged) {
  const Phrase p = phrase();
  const double G = 0.5;
  const Mix mix = mixAtSnr(input(p, -12), G);
  const auto& r = mix.record;
  ASSERT_EQ(r.frames, static_cast<int64_t>(p.speech.size()) + 2 * static_cast<int64_t>(0.25 * kRate));
  EXPECT_EQ(r.speechOffset, 4000);
  EXPECT_EQ(r.logatome.start, p.segments.logatome.start + 4000);
  EXPECT_NEAR(r.logatome.start_s, 0.85, 1e-12);
  const auto u = uniformWhiteNoise(r.frames, r.seed);
  const auto w = raisedCosineEnvelope(r.frames, 800);
  for (int64_t n = 0; n < r.frames; ++n) {
    const int64_t k = n - r.speechOffset;
    const double speech =
        (k >= 0 && k < static_cast<int64_t>(p.speech.size())) ? p.speech[static_cast<size_t>(k)] : 0.0;
    const double noise = mix.samples[static_cast<size_t>(n)] - G * r.speechGain * speech;
    ASSERT_NEAR(noise, G * r.noiseAmplitude * w[static_cast<size_t>(n)] * u[static_cast<size_t>(n)], 1e-15)
        << n;
  }
  EXPECT_LT(std::fabs(mix.samples[0]), G * r.noiseAmplitude * 1e-5);  // faded in from ~0
  EXPECT_LT(std::fabs(mix.samples.back()), G * r.noiseAmplitude * 1e-5);
}

TEST(SnrMixer, SilentLogatomeIsAnError) {
  Phrase p = phrase(0.0);
  EXPECT_THROW(mixAtSnr(input(p, 0)), InputError);
}

TEST(LevelPolicy, OneGlobalGainKeepsEveryFileUnderThePeakLimit) {
  // Loud enough that the −24 dB files would clip at unit gain.
  const Phrase p = phrase();
  std::vector<MixInput> inputs;
  for (double snr : {0.0, -12.0, -24.0}) {
    MixInput in = input(p, snr, 100 + static_cast<uint64_t>(-snr));
    in.levels.policy = LevelPolicy::FixedSpeech;
    in.levels.speechRms_dbfs = -20;
    inputs.push_back(in);
  }
  LevelSettings levels;
  levels.peakLimit_dbfs = -1;
  const SetGain gain = computeSetGain(inputs, levels);
  ASSERT_GT(gain.setPeakAtUnitGain, 1.0);
  ASSERT_LT(gain.globalGain, 1.0);
  const double limit = std::pow(10.0, -1.0 / 20);
  double setPeak = 0;
  std::vector<double> speechLevels;
  for (const MixInput& in : inputs) {
    Mix mix = mixAtSnr(in, gain.globalGain);
    EXPECT_EQ(mix.record.globalGain, gain.globalGain);
    EXPECT_NEAR(mix.record.measuredSnr_db, in.targetSnr_db, 1e-9);
    const auto master = toMaster(mix, p.speech, MasterEncoding::Pcm24).toDouble();
    for (double v : master) {
      EXPECT_LE(std::fabs(v), limit);
      setPeak = std::max(setPeak, std::fabs(v));
    }
    speechLevels.push_back(mix.record.speechRms_dbfs);
  }
  EXPECT_NEAR(setPeak, limit, 1e-5);  // the gain is as large as the limit allows
  // Never per-file normalisation: the speech level is the same in every file.
  for (double level : speechLevels) EXPECT_NEAR(level, -20 + 20 * std::log10(gain.globalGain), 1e-9);
}

TEST(LevelPolicy, QuietSetsKeepUnitGain) {
  LevelSettings levels;
  EXPECT_EQ(globalGainFor(0.5, levels), 1.0);
  EXPECT_NEAR(globalGainFor(2.0, levels), (std::pow(10.0, -1.0 / 20) - 0x1.0p-23) / 2.0, 1e-15);
}

phonetics::Transcription words(std::vector<phonetics::Word> w) {
  phonetics::Transcription t;
  t.sourceFile = "papa.TextGrid";
  t.phones.push_back({"sil", 0, 1.0});
  t.words = std::move(w);
  return t;
}

Item papa() {
  Item item;
  item.id = "papa";
  item.orthography = "PAPA";
  item.transcription = parsePhonemic("ˈpapɐ", {});
  return item;
}

TEST(Logatome, LastWordAndCarrierSpan) {
  const auto t = words({{"Eu", 0.05, 0.2}, {"falo", 0.2, 0.5}, {"PAPA", 0.55, 0.9}, {"", 0.9, 1.0}});
  const PhraseSegments s = findPhraseSegments(t, papa(), LogatomeWordRule::Last, 22050, 22050);
  EXPECT_EQ(s.logatome.start, 12128);  // round(0.55 · 22050) = 12127.5 → 12128
  EXPECT_EQ(s.logatome.end, 19845);
  EXPECT_NEAR(s.logatome.start_s, 12128.0 / 22050, 1e-15);
  EXPECT_EQ(s.carrier.start, 1103);
  EXPECT_EQ(s.carrier.end, 11025);
}

TEST(Logatome, MatchRuleFindsTheItemByIdOrthographyOrTranscription) {
  const Item item = papa();
  for (const char* label : {"papa", "PAPA", "ˈpapɐ"}) {
    const auto t = words({{"Eu", 0.0, 0.2}, {"falo", 0.2, 0.5}, {label, 0.5, 0.8}, {"obrigado", 0.8, 1.0}});
    const PhraseSegments s = findPhraseSegments(t, item, LogatomeWordRule::Match, 1000, 1000);
    EXPECT_EQ(s.logatome.start, 500) << label;
    EXPECT_EQ(s.logatome.end, 800) << label;
  }
}

TEST(Logatome, Errors) {
  const Item item = papa();
  try {
    findPhraseSegments(words({{"Eu", 0, 0.2}, {"falo", 0.2, 0.5}, {"PIPI", 0.5, 0.8}}), item,
                       LogatomeWordRule::Match, 1000, 1000);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "papa.TextGrid");
    EXPECT_NE(std::string(e.what()).find("\"PIPI\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(findPhraseSegments(words({}), item, LogatomeWordRule::Last, 1000, 1000), InputError);
  EXPECT_THROW(findPhraseSegments(words({{"PAPA", 1.5, 1.8}}), item, LogatomeWordRule::Last, 1000, 1000),
               InputError);
}

}  // namespace
}  // namespace fala::stimuli
