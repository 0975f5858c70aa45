// AudioBuffer, readAudio, fromDouble and writeWav over libsndfile.
//
// The policy (docs/media.md, "Sample encodings"): samples stay in the file's
// own encoding. Integer PCM is read with sf_readf_int, which left-justifies
// every width to int32 (a 16-bit s becomes s << 16) and is bit-exact; float
// and double files are read as float/double (libsndfile leaves float data
// unscaled), stored in `fp` as doubles, which hold float32 values exactly.
#include "fala/media/audio.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <sndfile.h>

#include "fala/core/error.h"
#include "fala/core/files.h"

namespace fala::media {
namespace fs = std::filesystem;

namespace {

constexpr double kInt32Scale = 2147483648.0;  // 2^31: left-justified full scale

struct SndfileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};
using SndfilePtr = std::unique_ptr<SNDFILE, SndfileCloser>;

/// Bits of an integer encoding (its samples' low 32 - bits bits are zero).
int integerBits(SampleEncoding e) {
  switch (e) {
    case SampleEncoding::Pcm16:
      return 16;
    case SampleEncoding::Pcm24:
      return 24;
    case SampleEncoding::Pcm32:
      return 32;
    default:
      return 0;
  }
}

/// Maps a libsndfile subtype to the encoding that holds its decoded samples
/// exactly. Codecs that decode to at most 16 significant bits become Pcm16.
/// Lossy perceptual codecs are refused: their decoded samples depend on the
/// decoder, so a clip could not be "bit-identical to the input".
SampleEncoding encodingOf(int subtype, const fs::path& path) {
  switch (subtype) {
    case SF_FORMAT_PCM_S8:
    case SF_FORMAT_PCM_U8:
    case SF_FORMAT_PCM_16:
    case SF_FORMAT_ULAW:
    case SF_FORMAT_ALAW:
    case SF_FORMAT_IMA_ADPCM:
    case SF_FORMAT_MS_ADPCM:
    case SF_FORMAT_VOX_ADPCM:
    case SF_FORMAT_GSM610:
    case SF_FORMAT_G721_32:
    case SF_FORMAT_G723_24:
    case SF_FORMAT_G723_40:
    case SF_FORMAT_DWVW_12:
    case SF_FORMAT_DWVW_16:
    case SF_FORMAT_DPCM_8:
    case SF_FORMAT_DPCM_16:
      return SampleEncoding::Pcm16;
    case SF_FORMAT_PCM_24:
    case SF_FORMAT_DWVW_24:
      return SampleEncoding::Pcm24;
    case SF_FORMAT_PCM_32:
      return SampleEncoding::Pcm32;
    case SF_FORMAT_FLOAT:
      return SampleEncoding::Float32;
    case SF_FORMAT_DOUBLE:
      return SampleEncoding::Float64;
    case SF_FORMAT_VORBIS:
    case SF_FORMAT_OPUS:
    case SF_FORMAT_MPEG_LAYER_I:
    case SF_FORMAT_MPEG_LAYER_II:
    case SF_FORMAT_MPEG_LAYER_III:
      throw InputError(
          {path.string()},
          "unsupported sample encoding: lossy compressed audio (Vorbis, Opus, MPEG) cannot be kept "
          "bit-exact; convert it to WAV or FLAC first");
    default: {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%04x", subtype);
      throw InputError({path.string()}, std::string("unsupported sample encoding (libsndfile subtype ") +
                                            hex + "); expected integer PCM, float or double");
    }
  }
}

SndfilePtr openForRead(const fs::path& path, SF_INFO& info) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError({path.string()}, "audio file not found");
  if (fs::is_directory(path, ec)) throw InputError({path.string()}, "expected an audio file, found a folder");
  info = SF_INFO{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (!f) {
    throw InputError({path.string()},
                     std::string("not a readable audio file (libsndfile: ") + sf_strerror(nullptr) + ")");
  }
  return SndfilePtr(f);
}

/// sf_open_virtual() over bytes in memory: a read-only cursor.
struct MemoryFile {
  std::span<const uint8_t> bytes;
  sf_count_t pos = 0;

  static sf_count_t length(void* self) {
    return static_cast<sf_count_t>(static_cast<MemoryFile*>(self)->bytes.size());
  }
  static sf_count_t seek(sf_count_t offset, int whence, void* self) {
    auto* m = static_cast<MemoryFile*>(self);
    const sf_count_t size = static_cast<sf_count_t>(m->bytes.size());
    const sf_count_t base = whence == SEEK_CUR ? m->pos : whence == SEEK_END ? size : 0;
    // Offsets come from the file's own header: like a file, allow past the end
    // (reads there give 0 bytes) but refuse a negative position or an overflow.
    if ((offset > 0 && base > std::numeric_limits<sf_count_t>::max() - offset) || base + offset < 0)
      return -1;
    m->pos = base + offset;
    return m->pos;
  }
  static sf_count_t read(void* ptr, sf_count_t count, void* self) {
    auto* m = static_cast<MemoryFile*>(self);
    const sf_count_t size = static_cast<sf_count_t>(m->bytes.size());
    const sf_count_t n = count <= 0 || m->pos >= size ? 0 : std::min(count, size - m->pos);
    if (n > 0) std::memcpy(ptr, m->bytes.data() + m->pos, static_cast<size_t>(n));
    m->pos += n;
    return n;
  }
  static sf_count_t write(const void*, sf_count_t, void*) { return 0; }
  static sf_count_t tell(void* self) { return static_cast<MemoryFile*>(self)->pos; }
};

/// Reads all frames with `readChunk(ptr, frames)`; fails if fewer than the
/// header announced could be read (a truncated data chunk). The buffer grows
/// with what is decoded, never to the header's count up front: a header may
/// announce any number of frames (SF_COUNT_MAX for a FLAC stream of unknown
/// length); sizing it from the header threw an uncaught std::length_error
/// (found by fuzz/wav_fuzzer).
template <typename T, typename ReadFn>
std::vector<T> readAll(const fs::path& path, const SF_INFO& info, ReadFn readChunk) {
  const auto channels = static_cast<size_t>(info.channels);
  const size_t chunk = std::max<size_t>(1, (size_t{1} << 16) / channels);  // frames per read
  std::vector<T> out;
  size_t done = 0;  // in frames
  const size_t wanted = static_cast<size_t>(info.frames);
  while (done < wanted) {
    const size_t n = std::min(chunk, wanted - done);
    out.resize((done + n) * channels);
    const sf_count_t got = readChunk(out.data() + done * channels, static_cast<sf_count_t>(n));
    if (got <= 0) break;
    done += static_cast<size_t>(got);
  }
  out.resize(done * channels);
  if (done != wanted) {
    throw InputError({path.string()}, "truncated audio: the header announces " + std::to_string(wanted) +
                                          " frames but only " + std::to_string(done) + " could be read");
  }
  return out;
}

/// Refuses a float file holding NaN or ±Inf: such a sample would be copied
/// into a clip or a mix as it is (a silent or exploding stimulus). The message
/// names the file and the time of the first one.
void checkFinite(const fs::path& path, const std::vector<double>& samples, int channels, int sampleRate) {
  for (size_t i = 0; i < samples.size(); ++i) {
    const double x = samples[i];
    if (std::isfinite(x)) continue;
    const size_t frame = i / static_cast<size_t>(channels), channel = i % static_cast<size_t>(channels);
    char at[160];
    std::snprintf(at, sizeof at, "%.6f s (sample frame %zu, channel %zu)",
                  static_cast<double>(frame) / sampleRate, frame, channel);
    const char* what = std::isnan(x) ? "NaN" : (x > 0 ? "+Inf" : "-Inf");
    throw InputError({path.string()}, std::string("non-finite sample: ") + what + " at " + at +
                                          "; audio must hold finite samples (repair or re-export the file)");
  }
}

}  // namespace

int64_t AudioBuffer::frames() const {
  if (channels <= 0) return 0;
  const size_t n = isFloat() ? fp.size() : pcm.size();
  return static_cast<int64_t>(n / static_cast<size_t>(channels));
}

double AudioBuffer::sample(int64_t frame, int channel) const {
  const size_t i = static_cast<size_t>(frame) * static_cast<size_t>(channels) + static_cast<size_t>(channel);
  return isFloat() ? fp.at(i) : static_cast<double>(pcm.at(i)) / kInt32Scale;
}

std::vector<double> AudioBuffer::toDouble() const {
  if (isFloat()) return fp;
  std::vector<double> out(pcm.size());
  for (size_t i = 0; i < pcm.size(); ++i) out[i] = static_cast<double>(pcm[i]) / kInt32Scale;
  return out;
}

std::vector<double> AudioBuffer::mono() const {
  const int64_t n = frames();
  std::vector<double> out(static_cast<size_t>(n), 0.0);
  for (int64_t f = 0; f < n; ++f) {
    double sum = 0.0;
    for (int c = 0; c < channels; ++c) sum += sample(f, c);
    out[static_cast<size_t>(f)] = sum / channels;
  }
  return out;
}

namespace {

/// The decoding both readers share, from a file libsndfile has opened.
AudioBuffer readOpened(const fs::path& path, SNDFILE* f, const SF_INFO& info) {
  if (info.channels <= 0 || info.samplerate <= 0) {
    throw InputError({path.string()}, "audio header gives no channels or no sample rate");
  }
  if (info.frames <= 0) throw InputError({path.string()}, "audio file holds no samples (0 frames)");
  if (info.frames == SF_COUNT_MAX)
    throw InputError({path.string()},
                     "the audio header does not give the number of frames (a stream of unknown length); "
                     "convert it to WAV or FLAC with a complete header");
  AudioBuffer audio;
  audio.sampleRate = info.samplerate;
  audio.channels = info.channels;
  audio.encoding = encodingOf(info.format & SF_FORMAT_SUBMASK, path);
  if (audio.encoding == SampleEncoding::Float32) {
    const std::vector<float> data =
        readAll<float>(path, info, [f](float* p, sf_count_t n) { return sf_readf_float(f, p, n); });
    audio.fp.assign(data.begin(), data.end());
  } else if (audio.encoding == SampleEncoding::Float64) {
    audio.fp = readAll<double>(path, info, [f](double* p, sf_count_t n) { return sf_readf_double(f, p, n); });
  } else {
    audio.pcm = readAll<int32_t>(path, info, [f](int* p, sf_count_t n) { return sf_readf_int(f, p, n); });
  }
  if (audio.isFloat()) checkFinite(path, audio.fp, audio.channels, audio.sampleRate);
  return audio;
}

}  // namespace

AudioBuffer readAudio(const fs::path& path) {
  SF_INFO info;
  SndfilePtr file = openForRead(path, info);
  return readOpened(path, file.get(), info);
}

AudioBuffer readAudioFromMemory(std::span<const uint8_t> bytes, const std::string& name) {
  MemoryFile memory{bytes};
  SF_VIRTUAL_IO io{&MemoryFile::length, &MemoryFile::seek, &MemoryFile::read, &MemoryFile::write,
                   &MemoryFile::tell};
  SF_INFO info{};
  SNDFILE* f = sf_open_virtual(&io, SFM_READ, &info, &memory);
  if (!f) {
    throw InputError({name},
                     std::string("not a readable audio file (libsndfile: ") + sf_strerror(nullptr) + ")");
  }
  SndfilePtr file(f);
  return readOpened(name, f, info);
}

/// Quantises one value to a left-justified int32 of `bits` significant bits.
/// +1.0 maps to the largest code (an error of under one LSB, the usual
/// asymmetric full scale); anything beyond ±1 is refused.
static int32_t quantise(double x, int bits) {
  const double scale = std::ldexp(1.0, bits - 1);  // 2^(bits-1)
  const double maxCode = scale - 1.0;
  double q = std::nearbyint(x * scale);  // round half to even (the FP default)
  if (q > maxCode) q = maxCode;          // only x in (maxCode/scale, 1]; beyond 1 was refused
  const auto code = static_cast<int64_t>(q);
  return static_cast<int32_t>(static_cast<uint32_t>(code) << (32 - bits));
}

AudioBuffer fromDouble(const std::vector<double>& interleaved, int sampleRate, int channels,
                       SampleEncoding encoding) {
  if (sampleRate <= 0 || channels <= 0)
    throw std::invalid_argument("fromDouble: sample rate and channels must be > 0");
  if (interleaved.size() % static_cast<size_t>(channels) != 0) {
    throw std::invalid_argument("fromDouble: sample count is not a multiple of the channel count");
  }
  AudioBuffer audio;
  audio.sampleRate = sampleRate;
  audio.channels = channels;
  audio.encoding = encoding;
  for (size_t i = 0; i < interleaved.size(); ++i) {
    const double x = interleaved[i];
    if (!(std::fabs(x) <= 1.0)) {  // also catches NaN
      const size_t frame = i / static_cast<size_t>(channels), channel = i % static_cast<size_t>(channels);
      throw InputError({"", 0, "frame " + std::to_string(frame) + ", channel " + std::to_string(channel)},
                       "sample value " + std::to_string(x) +
                           " is beyond full scale ±1; lower the level instead of clipping");
    }
  }
  if (encoding == SampleEncoding::Float32) {
    audio.fp.resize(interleaved.size());
    for (size_t i = 0; i < interleaved.size(); ++i) audio.fp[i] = static_cast<float>(interleaved[i]);
  } else if (encoding == SampleEncoding::Float64) {
    audio.fp = interleaved;
  } else {
    const int bits = integerBits(encoding);
    audio.pcm.resize(interleaved.size());
    for (size_t i = 0; i < interleaved.size(); ++i) audio.pcm[i] = quantise(interleaved[i], bits);
  }
  return audio;
}

namespace {

/// Refuses buffers whose layout or samples the encoding cannot hold, so that
/// libsndfile never truncates bits or clips silently.
void checkWritable(const AudioBuffer& audio) {
  if (audio.sampleRate <= 0 || audio.channels <= 0) {
    throw std::invalid_argument("writeWav: sample rate and channels must be > 0");
  }
  const size_t n = audio.isFloat() ? audio.fp.size() : audio.pcm.size();
  if (n % static_cast<size_t>(audio.channels) != 0 ||
      (audio.isFloat() ? !audio.pcm.empty() : !audio.fp.empty())) {
    throw std::invalid_argument("writeWav: the buffer's samples do not match its encoding and channel count");
  }
  if (audio.encoding == SampleEncoding::Float32) {
    for (double x : audio.fp) {
      if (static_cast<double>(static_cast<float>(x)) != x && !std::isnan(x)) {
        throw std::invalid_argument(
            "writeWav: a Float32 buffer holds a value float32 cannot represent exactly");
      }
    }
  }
  const int bits = integerBits(audio.encoding);
  if (bits > 0 && bits < 32) {
    const uint32_t lowMask = (1u << (32 - bits)) - 1u;
    for (int32_t s : audio.pcm) {
      if ((static_cast<uint32_t>(s) & lowMask) != 0) {
        throw std::invalid_argument("writeWav: a " + std::to_string(bits) +
                                    "-bit buffer holds samples with more than " + std::to_string(bits) +
                                    " significant bits");
      }
    }
  }
}

int sndfileFormat(const AudioBuffer& audio) {
  int sub = 0;
  switch (audio.encoding) {
    case SampleEncoding::Pcm16:
      sub = SF_FORMAT_PCM_16;
      break;
    case SampleEncoding::Pcm24:
      sub = SF_FORMAT_PCM_24;
      break;
    case SampleEncoding::Pcm32:
      sub = SF_FORMAT_PCM_32;
      break;
    case SampleEncoding::Float32:
      sub = SF_FORMAT_FLOAT;
      break;
    case SampleEncoding::Float64:
      sub = SF_FORMAT_DOUBLE;
      break;
  }
  // WAVE_FORMAT_EXTENSIBLE is what the WAVE spec asks for beyond 2 channels or
  // 16-bit integer PCM; plain WAVE otherwise, for the widest compatibility.
  const bool extensible = audio.channels > 2 || audio.encoding == SampleEncoding::Pcm24 ||
                          audio.encoding == SampleEncoding::Pcm32;
  return (extensible ? SF_FORMAT_WAVEX : SF_FORMAT_WAV) | sub;
}

}  // namespace

void writeWav(const fs::path& path, const AudioBuffer& audio, Sync sync) {
  checkWritable(audio);
  AtomicOutput out(path);
  SF_INFO info{};
  info.samplerate = audio.sampleRate;
  info.channels = audio.channels;
  info.format = sndfileFormat(audio);
  if (!sf_format_check(&info)) throw SystemError("libsndfile refuses the WAV format for " + path.string());
  {
    SndfilePtr file(sf_open(out.tempPath().c_str(), SFM_WRITE, &info));
    if (!file) throw SystemError("cannot create " + out.tempPath().string() + ": " + sf_strerror(nullptr));
    sf_command(file.get(), SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);  // byte-stable float files
    const sf_count_t frames = audio.frames();
    sf_count_t written = 0;
    if (audio.encoding == SampleEncoding::Float32) {
      const std::vector<float> data(audio.fp.begin(), audio.fp.end());
      written = sf_writef_float(file.get(), data.data(), frames);
    } else if (audio.encoding == SampleEncoding::Float64) {
      written = sf_writef_double(file.get(), audio.fp.data(), frames);
    } else {
      written = sf_writef_int(file.get(), audio.pcm.data(), frames);
    }
    if (written != frames) {
      throw SystemError("cannot write " + out.tempPath().string() + ": " + sf_strerror(file.get()));
    }
    if (sf_close(file.release()) != 0) throw SystemError("cannot finish " + out.tempPath().string());
  }
  out.commit(sync);
}

}  // namespace fala::media
