// What a clip holds, read with the FFmpeg libraries directly (libavformat /
// libavcodec), independently of fala_media's ClipReader: the oracle of the
// clip tests.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fala::test {

struct ProbedClip {
  std::string videoCodec, audioCodec, pixelFormat;
  int width = 0, height = 0;
  int sampleRate = 0, channels = 0;
  std::vector<double> videoPts_s;          ///< per video packet, in decode order, pts × time base
  int64_t decodedFrames = 0;               ///< frames out of the FFV1 decoder
  std::vector<std::vector<uint8_t>> rgba;  ///< decoded frames as RGBA8 (when asked for)
  std::vector<uint8_t> audioBytes;         ///< every audio packet's payload, concatenated
  double firstAudioPts_s = -1;
};

/// Opens, demuxes and decodes the video; throws std::runtime_error on failure.
ProbedClip probeClip(const std::filesystem::path& path, bool keepFrames = false);

/// The bytes of a WAV file's "data" chunk (the raw PCM as stored), walking
/// the RIFF chunks; throws std::runtime_error when there is none.
std::vector<uint8_t> wavDataChunk(const std::filesystem::path& path);

}  // namespace fala::test
