// Run-time mixes of adaptive procedures; see runtime_mix.h.
#include "fala/stimuli/runtime_mix.h"

#include <cmath>

#include "fala/core/error.h"

namespace fala::stimuli {
namespace fs = std::filesystem;

namespace {

std::string extensionOf(const std::string& pattern, const std::string& fallback) {
  const std::string ext = fs::path(pattern).extension().string();
  return ext.empty() ? fallback : ext;
}

}  // namespace

fs::path cleanSpeechWav(const Protocol& p, const fs::path& dir, size_t i) {
  const std::string ext =
      p.speech.source == SpeechSource::Tts ? ".wav" : extensionOf(p.speech.recordings.audio, ".wav");
  return dir / "speech" / (p.items.at(i).id + ext);
}

fs::path cleanSpeechTextGrid(const Protocol& p, const fs::path& dir, size_t i) {
  const std::string ext = p.speech.source == SpeechSource::Tts
                              ? ".TextGrid"
                              : extensionOf(p.speech.recordings.textgrid, ".TextGrid");
  return dir / "speech" / (p.items.at(i).id + ext);
}

RuntimeMixer::RuntimeMixer(const Protocol& protocol, const fs::path& dir, double globalGain)
    : protocol_(protocol), globalGain_(globalGain) {
  if (!(globalGain > 0 && globalGain <= 1))
    throw InputError({(dir / "manifest.json").string(), 0, "global_gain"},
                     "expected the set's global gain in (0, 1]");
  for (size_t i = 0; i < protocol.items.size(); ++i)
    speech_.push_back(loadCleanSpeech(protocol, i, cleanSpeechWav(protocol, dir, i),
                                      cleanSpeechTextGrid(protocol, dir, i)));
}

size_t RuntimeMixer::gridIndex(double snr_db) const {
  const std::vector<double>& grid = protocol_.noise.snrs_db;
  if (protocol_.procedure.adaptive()) {
    const double k = (snr_db - protocol_.procedure.min_db) / protocol_.procedure.grid_db;
    const auto index = static_cast<int64_t>(std::llround(k));
    if (std::fabs(k - static_cast<double>(index)) < 1e-6 && index >= 0 &&
        index < static_cast<int64_t>(grid.size()))
      return static_cast<size_t>(index);
  } else {
    for (size_t j = 0; j < grid.size(); ++j)
      if (grid[j] == snr_db) return j;
  }
  throw InputError({protocol_.path.string(), protocol_.procedure.line, "snr_db"},
                   "SNR " + snrLabel(snr_db) + " dB is not on the protocol's SNR grid");
}

size_t RuntimeMixer::itemIndex(std::string_view id) const {
  for (size_t i = 0; i < protocol_.items.size(); ++i)
    if (protocol_.items[i].id == id) return i;
  throw InputError({protocol_.path.string(), 0, "items"}, "no item \"" + std::string(id) + "\"");
}

media::AudioBuffer RuntimeMixer::mix(size_t item, double snr_db, MixRecord* record) const {
  const CleanSpeech& s = speech_.at(item);
  // The build's own path (AudioSet::render): the grid index names the noise seed.
  Mix m = mixAtSnr(mixInputFor(protocol_, s, gridIndex(snr_db)), globalGain_);
  media::AudioBuffer out = toMaster(m, s.mono, protocol_.levels.master);
  if (record) *record = m.record;
  return out;
}

}  // namespace fala::stimuli
