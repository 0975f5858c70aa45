// Audio output through OpenAL Soft, and the playback clock video is locked to.
//
// clock_s() is the audio time being heard now, in seconds from the buffer's
// first sample: the source's play offset minus the output latency
// (AL_SOFT_source_latency, AL_SEC_OFFSET_LATENCY_SOFT) when the extension is
// there, else AL_SAMPLE_OFFSET / rate (which runs ahead of the speaker by the
// device latency). The clock is
//   - 0 before start(); clamped to [0, duration_s()];
//   - monotone within one playback (never steps back, even when the device
//     reports a smaller offset after a stall);
//   - duration_s() once the source has played to its end;
//   - frozen at its last value after stop(); start() restarts it from 0.
// With no sound card, OpenAL Soft's null driver (ALSOFT_DRIVERS=null, set
// before the first player opens a device) plays to nowhere on the wall clock.
#pragma once

#include <memory>
#include <string>

#include "fala/media/audio.h"

namespace fala::media {

/// Plays one AudioBuffer from a static OpenAL buffer. Samples go out as
/// float32 (AL_EXT_FLOAT32: exact for every encoding up to 24 bits), else
/// 16-bit; 1 and 2 channels as they are, more channels averaged to mono.
/// Thread-safe: clock_s() and isPlaying() may be called from any thread.
class AudioPlayer {
 public:
  /// Opens the default output device. SystemError when there is none (the
  /// message suggests ALSOFT_DRIVERS=null); std::invalid_argument for an empty buffer.
  explicit AudioPlayer(const AudioBuffer& audio);
  ~AudioPlayer();
  AudioPlayer(const AudioPlayer&) = delete;
  AudioPlayer& operator=(const AudioPlayer&) = delete;

  /// Plays from the first sample (restarting if already playing).
  void start();
  /// Stops playback; the clock keeps its last value.
  void stop();
  bool isPlaying() const;
  /// The audio time heard now (see the file comment), seconds.
  double clock_s() const;
  double duration_s() const;
  /// Whether clock_s() subtracts the device latency (AL_SOFT_source_latency).
  bool latencyCompensated() const;
  /// The output device, as OpenAL names it.
  std::string deviceName() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fala::media
