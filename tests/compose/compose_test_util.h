// Helpers of the compose tests: the demo utterance, test audio of any
// encoding, rate and layout, and the output-folder checks of bad-input tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "fala/compose/speech_like.h"
#include "fala/media/audio.h"
#include "fala/phonetics/transcription_io.h"

#include "support/test_support.h"

namespace fala::test {

inline std::filesystem::path demoTextGrid() {
  return sourceDir() / "data/demo/eu-falo-papa.TextGrid";
}

inline phonetics::Transcription demoTranscription() {
  return phonetics::readTranscription(demoTextGrid());
}

/// Audio of `duration_s` in the given layout: channel 0 the speech-like signal
/// of the demo utterance (resampled by construction at `rate`), channel 1 a
/// different signal (a slow chirp) so that swapped channels would show. Low
/// bits are exercised: the values are not on a 16-bit grid unless the
/// encoding is 16-bit.
inline media::AudioBuffer testAudio(media::SampleEncoding encoding, int rate, int channels,
                                    double duration_s) {
  compose::SpeechLikeOptions so;
  so.sampleRate = rate;
  const std::vector<double> speech = compose::speechLike(demoTranscription(), so).toDouble();
  const auto frames = static_cast<size_t>(std::llround(duration_s * rate));
  std::vector<double> v(frames * channels, 0.0);
  for (size_t i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / rate;
    const double s = i < speech.size() ? speech[i] : 0.0;
    v[i * channels] = s + 1e-4 * std::sin(0.37 * static_cast<double>(i));  // fills the low bits
    if (channels > 1) v[i * channels + 1] = 0.3 * std::sin(2 * 3.14159265358979 * (200 + 300 * t) * t);
  }
  return media::fromDouble(v, rate, channels, encoding);
}

/// The names in a folder (to check that nothing was left behind).
inline std::vector<std::string> folderEntries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace fala::test
