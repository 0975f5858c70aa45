// The committed demo audio (data/demo/eu-falo-papa.wav) is what
// tools/make_demo_audio writes from the demo TextGrid: fala's synthetic
// speech-like signal, 1.6 s at 22050 Hz mono 16-bit, silent in the pauses.
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "fala/compose/speech_like.h"

#include "compose_test_util.h"

namespace fala::test {
namespace {

double rms(const media::AudioBuffer& a, double from_s, double to_s) {
  const auto i0 = static_cast<int64_t>(from_s * a.sampleRate), i1 = static_cast<int64_t>(to_s * a.sampleRate);
  double sum = 0;
  for (int64_t i = i0; i < i1; ++i) sum += a.sample(i, 0) * a.sample(i, 0);
  return std::sqrt(sum / static_cast<double>(i1 - i0));
}

TEST(DemoAudio, IsTheGeneratorsOutputForTheDemoTranscription) {
  const media::AudioBuffer committed = media::readAudio(sourceDir() / "data/demo/eu-falo-papa.wav");
  ASSERT_EQ(committed.sampleRate, 22050);
  ASSERT_EQ(committed.channels, 1);
  ASSERT_EQ(committed.encoding, media::SampleEncoding::Pcm16);
  ASSERT_EQ(committed.frames(), 35280);  // exactly 1.6 s
  const media::AudioBuffer regenerated = compose::speechLike(demoTranscription());
  ASSERT_EQ(regenerated.pcm.size(), committed.pcm.size());
  // Bit-identical on the machine that made it; elsewhere libm's sin may round
  // a value across a 16-bit step, so allow 1 LSB.
  int64_t differing = 0;
  for (size_t i = 0; i < committed.pcm.size(); ++i) {
    const int64_t d = std::llabs(static_cast<int64_t>(committed.pcm[i] >> 16) - (regenerated.pcm[i] >> 16));
    ASSERT_LE(d, 1) << "sample " << i;
    differing += d != 0;
  }
  EXPECT_LE(differing, 10);
}

TEST(DemoAudio, FollowsThePhoneTier) {
  const media::AudioBuffer a = compose::speechLike(demoTranscription());
  EXPECT_EQ(rms(a, 0.0, 0.15), 0.0);   // leading pause: digital silence
  EXPECT_EQ(rms(a, 1.45, 1.6), 0.0);   // trailing pause
  EXPECT_GT(rms(a, 0.50, 0.60), 0.1);  // [a] of "falo": voiced, loud
  EXPECT_GT(rms(a, 0.95, 1.09), 0.1);  // [a] of "papa"
  // [p] of "papa" (0.80–0.92 s): a silent closure, then a burst in its last 15 ms.
  EXPECT_LT(rms(a, 0.81, 0.90), 1e-3);
  EXPECT_GT(rms(a, 0.906, 0.919), 0.05);
  // [f] (0.35–0.47 s): noise, weaker than the vowels.
  const double f = rms(a, 0.37, 0.45);
  EXPECT_GT(f, 0.05);
  EXPECT_LT(f, rms(a, 0.50, 0.60));
}

TEST(DemoAudio, IsDeterministic) {
  const phonetics::Transcription t = demoTranscription();
  EXPECT_TRUE(compose::speechLike(t).pcm == compose::speechLike(t).pcm);
}

}  // namespace
}  // namespace fala::test
