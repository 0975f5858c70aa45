// Float WAV fixtures written with libsndfile directly (not through fala's own
// writer, which refuses non-finite samples), for the tests of NaN and Inf input.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <vector>

#include <sndfile.h>

namespace fala::test {

/// Writes interleaved 32-bit float samples as they are (NaN and ±Inf included).
inline void writeFloatWav(const std::filesystem::path& path, const std::vector<float>& samples,
                          int sampleRate, int channels = 1) {
  SF_INFO info{};
  info.samplerate = sampleRate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  if (!f) throw std::runtime_error("cannot create " + path.string());
  const sf_count_t frames = static_cast<sf_count_t>(samples.size()) / channels;
  const sf_count_t written = sf_writef_float(f, samples.data(), frames);
  sf_close(f);
  if (written != frames) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace fala::test
