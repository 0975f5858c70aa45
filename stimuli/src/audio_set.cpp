#include "fala/stimuli/audio_set.h"

#include <exception>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/stimuli/noise.h"
#include "fala/stimuli/recordings.h"
#include "fala/stimuli/tts.h"

namespace fala::stimuli {
namespace {

CleanSpeech fromAudio(const Protocol& protocol, size_t index, const media::AudioBuffer& audio,
                      phonetics::Transcription transcription) {
  CleanSpeech s;
  s.itemIndex = index;
  s.sampleRate = audio.sampleRate;
  s.mono = audio.mono();
  s.segments = findPhraseSegments(transcription, protocol.items[index], protocol.speech.logatomeWord,
                                  audio.sampleRate, audio.frames());
  s.transcription = std::move(transcription);
  return s;
}

CleanSpeech spoken(const Protocol& protocol, size_t index, const std::filesystem::path& dir) {
  const Item& item = protocol.items[index];
  SpokenPhrase phrase = speakPhrase(protocol.carrier, item, protocol.speech.tts);
  writeSpokenPhrase(phrase, dir, item.id);
  CleanSpeech s = fromAudio(protocol, index, phrase.audio, std::move(phrase.transcription));
  s.wav = dir / (item.id + ".wav");
  s.textgrid = dir / (item.id + ".TextGrid");
  return s;
}

CleanSpeech recorded(const Protocol& protocol, size_t index) {
  const RecordingFiles files = recordingFiles(protocol, protocol.items[index]);
  const media::AudioBuffer audio = media::readAudio(files.audio);
  phonetics::ReadOptions read;
  read.phoneTier = protocol.speech.recordings.phoneTier;
  read.wordTier = protocol.speech.recordings.wordTier;
  CleanSpeech s = fromAudio(protocol, index, audio, phonetics::readTranscription(files.textgrid, read));
  s.wav = files.audio;
  s.textgrid = files.textgrid;
  return s;
}

// A recording's WAV and TextGrid are copied, byte for byte, into the set
// (speech/<item>.<ext>): the set then holds everything `stimuli verify`
// reads, and no manifest path leads outside its folder.
void keepInSet(CleanSpeech& s, const std::string& itemId, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path wav = dir / (itemId + s.wav.extension().string());
  const std::filesystem::path textgrid = dir / (itemId + s.textgrid.extension().string());
  writeFileAtomic(wav, readFile(s.wav));
  writeFileAtomic(textgrid, readFile(s.textgrid));
  s.wav = wav;
  s.textgrid = textgrid;
}

}  // namespace

std::vector<CleanSpeech> prepareSpeech(const Protocol& protocol, const std::filesystem::path& speechDir) {
  checkRecordings(protocol);
  std::vector<CleanSpeech> out;
  std::vector<std::string> problems;  // recordings: every unreadable or inconsistent file, listed at once
  std::exception_ptr first;
  for (size_t i = 0; i < protocol.items.size(); ++i) {
    if (protocol.speech.source == SpeechSource::Tts) {
      try {
        out.push_back(spoken(protocol, i, speechDir));
      } catch (const InputError& e) {  // the speaker knows the item, not the protocol file
        throw InputError({protocol.path.string(), protocol.items[i].line, e.where().key}, e.message());
      }
      continue;
    }
    try {
      out.push_back(recorded(protocol, i));
    } catch (const InputError& e) {
      problems.push_back(e.what());
      if (!first) first = std::current_exception();
    }
  }
  if (problems.size() == 1) std::rethrow_exception(first);  // keeps its own file:line:key
  if (!problems.empty()) {
    std::string message = std::to_string(problems.size()) + " recordings are unusable:";
    for (const std::string& p : problems) message += "\n  " + p;
    throw InputError({protocol.path.string(), protocol.speech.recordings.line, "speech.recordings"}, message);
  }
  if (protocol.speech.source == SpeechSource::Recordings)
    for (CleanSpeech& s : out) keepInSet(s, protocol.items[s.itemIndex].id, speechDir);
  return out;
}

CleanSpeech loadCleanSpeech(const Protocol& protocol, size_t index, const std::filesystem::path& wav,
                            const std::filesystem::path& textgrid) {
  CleanSpeech s = fromAudio(protocol, index, media::readAudio(wav), phonetics::readTranscription(textgrid));
  s.wav = wav;
  s.textgrid = textgrid;
  return s;
}

MixInput mixInputFor(const Protocol& protocol, const CleanSpeech& speech, size_t snrIndex) {
  MixInput in;
  in.speech = speech.mono;
  in.sampleRate = speech.sampleRate;
  in.segments = speech.segments;
  in.targetSnr_db = protocol.noise.snrs_db.at(snrIndex);
  in.seed = noiseSeed(protocol.study.seed, speech.itemIndex, snrIndex);
  in.noise = protocol.noise;
  in.levels = protocol.levels;
  return in;
}

AudioSet::AudioSet(const Protocol& protocol, std::vector<CleanSpeech> speech)
    : protocol_(protocol), speech_(std::move(speech)) {
  std::vector<MixInput> inputs;
  for (const CleanSpeech& s : speech_)
    if (!(meanPower(s.mono, s.segments.logatome) > 0))
      throw InputError({s.textgrid.string(), 0, "words"},
                       "the logatome of item \"" + protocol_.items[s.itemIndex].id + "\" is silent in " +
                           s.wav.string() + ": an SNR over it is undefined");
  for (const CleanSpeech& s : speech_)
    for (size_t j = 0; j < protocol_.noise.snrs_db.size(); ++j)
      inputs.push_back(mixInputFor(protocol_, s, j));
  gain_ = computeSetGain(inputs, protocol_.levels);
}

AudioStimulus AudioSet::render(size_t itemIndex, size_t snrIndex) const {
  const CleanSpeech& s = speech_.at(itemIndex);
  Mix mix;
  try {
    mix = mixAtSnr(mixInputFor(protocol_, s, snrIndex), gain_.globalGain);
  } catch (const InputError& e) {
    throw InputError({s.wav.string(), 0, e.where().key}, e.message());
  }
  AudioStimulus out;
  out.itemIndex = itemIndex;
  out.snrIndex = snrIndex;
  out.master = toMaster(mix, s.mono, protocol_.levels.master);
  out.record = mix.record;
  return out;
}

}  // namespace fala::stimuli
