// AudioPlayer: one OpenAL Soft device, context, source and static buffer.
#include "fala/media/audio_player.h"

#include <AL/al.h>
#include <AL/alc.h>
#include <AL/alext.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "fala/core/error.h"

namespace fala::media {

namespace {

using Clock = std::chrono::steady_clock;

// OpenAL's current context is process-wide; every call sequence of a player
// runs under this lock with its own context made current.
std::mutex& alMutex() {
  static std::mutex m;
  return m;
}

// The device reports play offsets once per mixing period (tens of ms). Between
// two reports the clock advances with the wall clock from the moment a report
// was first seen — which is no earlier than the report itself, so this never
// runs ahead of the speaker — and by at most this much, in case the device stalls.
constexpr double kMaxExtrapolation_s = 0.1;

struct PcmUpload {
  ALenum format = 0;
  std::vector<float> f32;
  std::vector<int16_t> s16;
};

/// The samples as OpenAL takes them: float32 when available, else 16-bit.
PcmUpload uploadFormat(const AudioBuffer& audio, bool float32) {
  PcmUpload up;
  const bool stereo = audio.channels == 2;
  const std::vector<double> samples = audio.channels <= 2 ? audio.toDouble() : audio.mono();
  if (float32) {
    up.format = stereo ? AL_FORMAT_STEREO_FLOAT32 : AL_FORMAT_MONO_FLOAT32;
    up.f32.assign(samples.begin(), samples.end());
  } else {
    up.format = stereo ? AL_FORMAT_STEREO16 : AL_FORMAT_MONO16;
    up.s16.reserve(samples.size());
    for (double x : samples)
      up.s16.push_back(static_cast<int16_t>(std::clamp(std::lround(x * 32768.0), -32768L, 32767L)));
  }
  return up;
}

}  // namespace

struct AudioPlayer::Impl {
  ALCdevice* device = nullptr;
  ALCcontext* context = nullptr;
  ALuint buffer = 0, source = 0;
  LPALGETSOURCEDVSOFT getSourcedv = nullptr;
  int sampleRate = 0;
  double duration = 0.0;
  // Clock state (guarded by alMutex()).
  bool started = false;
  bool stoppedByUser = false;
  double raw = 0.0;             // last offset the device reported, seconds heard
  Clock::time_point rawSeenAt;  // when `raw` was first seen
  double clock = 0.0;           // last value returned (monotone)

  void makeCurrent() const {
    if (alcGetCurrentContext() != context) alcMakeContextCurrent(context);
  }

  double deviceOffset() const {
    if (getSourcedv) {
      ALdouble v[2] = {0.0, 0.0};  // offset, latency (seconds)
      getSourcedv(source, AL_SEC_OFFSET_LATENCY_SOFT, v);
      return v[0] - v[1];
    }
    ALint samples = 0;
    alGetSourcei(source, AL_SAMPLE_OFFSET, &samples);
    return static_cast<double>(samples) / sampleRate;
  }

  /// Advances the clock from the device's report, or from the wall clock
  /// while the report has not changed (see kMaxExtrapolation_s).
  double update() {
    if (!started) return clock;
    const Clock::time_point now = Clock::now();
    ALint state = AL_STOPPED;
    alGetSourcei(source, AL_SOURCE_STATE, &state);
    if (state == AL_PLAYING) {
      const double reported = deviceOffset();
      if (reported != raw) {
        raw = reported;
        rawSeenAt = now;
      }
    }
    double t = raw;
    if (!stoppedByUser) {
      // While playing: between reports. After the source stops: its tail still
      // in the device buffer, heard on the wall clock until the end.
      const double since = std::chrono::duration<double>(now - rawSeenAt).count();
      t = raw + (state == AL_PLAYING ? std::min(since, kMaxExtrapolation_s) : since);
    }
    clock = std::max(clock, std::clamp(t, 0.0, duration));
    return clock;
  }
};

AudioPlayer::AudioPlayer(const AudioBuffer& audio) : impl_(std::make_unique<Impl>()) {
  if (audio.frames() <= 0 || audio.sampleRate <= 0)
    throw std::invalid_argument("AudioPlayer: the buffer is empty");
  Impl& m = *impl_;
  std::lock_guard lock(alMutex());
  m.device = alcOpenDevice(nullptr);
  if (!m.device) {
    throw SystemError(
        "no audio output device could be opened (OpenAL Soft); with no sound card, run with "
        "ALSOFT_DRIVERS=null");
  }
  m.context = alcCreateContext(m.device, nullptr);
  if (!m.context || !alcMakeContextCurrent(m.context)) {
    if (m.context) alcDestroyContext(m.context);
    alcCloseDevice(m.device);
    throw SystemError("OpenAL: cannot create an audio context");
  }
  if (alIsExtensionPresent("AL_SOFT_source_latency")) {
    m.getSourcedv = reinterpret_cast<LPALGETSOURCEDVSOFT>(alGetProcAddress("alGetSourcedvSOFT"));
  }
  const PcmUpload up = uploadFormat(audio, alIsExtensionPresent("AL_EXT_FLOAT32"));
  m.sampleRate = audio.sampleRate;
  m.duration = audio.duration_s();
  alGetError();
  alGenBuffers(1, &m.buffer);
  const void* data = up.f32.empty() ? static_cast<const void*>(up.s16.data()) : up.f32.data();
  const size_t bytes = up.f32.empty() ? up.s16.size() * sizeof(int16_t) : up.f32.size() * sizeof(float);
  alBufferData(m.buffer, up.format, data, static_cast<ALsizei>(bytes), audio.sampleRate);
  alGenSources(1, &m.source);
  alSourcei(m.source, AL_BUFFER, static_cast<ALint>(m.buffer));
  alSourcei(m.source, AL_SOURCE_RELATIVE, AL_TRUE);  // no 3-D panning: plain playback
  if (alGetError() != AL_NO_ERROR) {
    throw SystemError("OpenAL: cannot load " + std::to_string(bytes) + " bytes of audio");
  }
}

AudioPlayer::~AudioPlayer() {
  Impl& m = *impl_;
  std::lock_guard lock(alMutex());
  m.makeCurrent();
  if (m.source) {
    alSourceStop(m.source);
    alDeleteSources(1, &m.source);
  }
  if (m.buffer) alDeleteBuffers(1, &m.buffer);
  alcMakeContextCurrent(nullptr);
  if (m.context) alcDestroyContext(m.context);
  if (m.device) alcCloseDevice(m.device);
}

void AudioPlayer::start() {
  Impl& m = *impl_;
  std::lock_guard lock(alMutex());
  m.makeCurrent();
  alSourceStop(m.source);
  alSourceRewind(m.source);
  m.started = true;
  m.stoppedByUser = false;
  m.raw = 0.0;
  m.clock = 0.0;
  m.rawSeenAt = Clock::now();
  alSourcePlay(m.source);
}

void AudioPlayer::stop() {
  Impl& m = *impl_;
  std::lock_guard lock(alMutex());
  m.makeCurrent();
  m.update();
  m.stoppedByUser = true;
  m.raw = m.clock;
  alSourceStop(m.source);
}

bool AudioPlayer::isPlaying() const {
  Impl& m = *impl_;
  std::lock_guard lock(alMutex());
  m.makeCurrent();
  if (!m.started || m.stoppedByUser) return false;
  return m.update() < m.duration;
}

double AudioPlayer::clock_s() const {
  Impl& m = *impl_;
  std::lock_guard lock(alMutex());
  m.makeCurrent();
  return m.update();
}

double AudioPlayer::duration_s() const {
  return impl_->duration;
}

bool AudioPlayer::latencyCompensated() const {
  return impl_->getSourcedv != nullptr;
}

std::string AudioPlayer::deviceName() const {
  std::lock_guard lock(alMutex());
  const ALCchar* name = alcGetString(impl_->device, ALC_DEVICE_SPECIFIER);
  return name ? name : "";
}

}  // namespace fala::media
