// Audio in memory and on disk (libsndfile).
//
// Samples are kept in their file's own encoding so that a clip's PCM can be
// bit-identical to its source: integer PCM as left-justified int32 (libsndfile's
// int view: a 16-bit sample s is s << 16), float files as float32 values.
// Positions are sample-frame indices; durations are frames / sampleRate.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "fala/core/files.h"

namespace fala::media {

/// How the samples are encoded in the source (and in PCM written from it).
enum class SampleEncoding { Pcm16, Pcm24, Pcm32, Float32, Float64 };

/// Interleaved audio. Exactly one of `pcm` (integer encodings) or `fp`
/// (float encodings) holds frames × channels samples.
struct AudioBuffer {
  int sampleRate = 0;
  int channels = 0;
  SampleEncoding encoding = SampleEncoding::Pcm16;
  std::vector<int32_t> pcm;  ///< integer encodings, left-justified to 32 bits
  std::vector<double> fp;    ///< float encodings, full scale ±1

  bool isFloat() const { return encoding == SampleEncoding::Float32 || encoding == SampleEncoding::Float64; }
  int64_t frames() const;
  double duration_s() const { return sampleRate > 0 ? static_cast<double>(frames()) / sampleRate : 0.0; }
  /// Sample (frame, channel) as a double in [-1, 1).
  double sample(int64_t frame, int channel) const;
  /// All samples as doubles in [-1, 1), interleaved (for analysis and mixing).
  std::vector<double> toDouble() const;
  /// Channel 0 … channels-1 averaged, as doubles.
  std::vector<double> mono() const;
};

/// Reads any file libsndfile reads (WAV, FLAC, AIFF …; any rate and layout).
/// InputError naming the file when it is missing, unreadable or empty, and when
/// a float file holds a NaN or an infinite sample (naming the first one's time).
AudioBuffer readAudio(const std::filesystem::path& path);

/// readAudio() of a file's bytes already in memory (libsndfile virtual I/O);
/// `name` is used in messages.
AudioBuffer readAudioFromMemory(std::span<const uint8_t> bytes, const std::string& name);

/// A buffer of doubles (±1 full scale) quantised to `encoding` (round to
/// nearest; values beyond full scale are an error, never silently clipped).
AudioBuffer fromDouble(const std::vector<double>& interleaved, int sampleRate, int channels,
                       SampleEncoding encoding);

/// Writes a WAV file (WAVE_FORMAT_EXTENSIBLE where needed) atomically.
void writeWav(const std::filesystem::path& path, const AudioBuffer& audio, Sync sync = Sync::Now);

}  // namespace fala::media
