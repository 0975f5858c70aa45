// espeak-ng pt-br through its C API, with phoneme input and phoneme events
// (tts.h). One process-wide mutex serialises every call into espeak-ng,
// whose synthesiser is global state.
#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>

#include <espeak-ng/speak_lib.h>

#include "fala/core/error.h"
#include "fala/core/text.h"
#include "fala/media/audio.h"
#include "fala/phonetics/inventory.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/stimuli/tts.h"

namespace fala::stimuli {
namespace {

// IPA → espeak-ng 1.51 "pt" phoneme mnemonics (the table pt-br uses). Checked
// one by one against the events espeak reports for "[[...]]" input; where
// espeak has two spellings the one it reports as a single phoneme event is
// used (ʎ is "l^": espeak's own "lh" spelling gives two events, l + j).
const std::map<std::string, std::string, std::less<>>& ipaToEspeak() {
  static const std::map<std::string, std::string, std::less<>> table = {
      // oral vowels; the unstressed reduced vowels ɪ ɐ ʊ of final syllables
      {"i", "i"},
      {"e", "e"},
      {"ɛ", "E"},
      {"a", "a"},
      {"ɔ", "O"},
      {"o", "o"},
      {"u", "u"},
      {"ɪ", "I"},
      {"ɐ", "&"},
      {"ʊ", "U"},
      // nasal vowels and glides
      {"ĩ", "i~"},
      {"ẽ", "e~"},
      {"ɐ̃", "&~"},
      {"õ", "o~"},
      {"ũ", "u~"},
      {"j", "j"},
      {"w", "w"},
      // consonants
      {"p", "p"},
      {"b", "b"},
      {"t", "t"},
      {"d", "d"},
      {"k", "k"},
      {"g", "g"},
      {"f", "f"},
      {"v", "v"},
      {"s", "s"},
      {"z", "z"},
      {"ʃ", "S"},
      {"ʒ", "Z"},
      {"tʃ", "tS"},
      {"dʒ", "dZ"},
      {"m", "m"},
      {"n", "n"},
      {"ɲ", "n^"},
      {"l", "l"},
      {"ʎ", "l^"},
      {"ɾ", "*"},
      {"ʁ", "x"},
  };
  return table;
}

std::mutex& espeakMutex() {
  static std::mutex m;
  return m;
}

struct Collector {
  std::vector<int16_t> samples;
  std::vector<EspeakPhonemeEvent> phonemes;
};

// The collector of the synthesis in progress; only touched under espeakMutex().
Collector* gCollector = nullptr;

// espeak calls this (on the synthesising thread, under our mutex) with audio
// chunks and the events that fall in them; event.sample is absolute.
int onSynth(short* wav, int count, espeak_EVENT* events) {
  if (!gCollector) return 0;
  if (wav && count > 0) gCollector->samples.insert(gCollector->samples.end(), wav, wav + count);
  for (espeak_EVENT* e = events; e && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type != espeakEVENT_PHONEME) continue;
    char name[9] = {0};
    std::memcpy(name, e->id.string, 8);
    gCollector->phonemes.push_back({name, static_cast<int64_t>(e->sample)});
  }
  return 0;  // continue synthesis
}

int initialiseOnce() {
  static int rate = 0;
  if (rate == 0) {
    rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                             espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
    if (rate <= 0) {
      rate = 0;
      throw SystemError("espeak-ng could not start (espeak_Initialize failed: is espeak-ng-data installed?)");
    }
    espeak_SetSynthCallback(onSynth);
  }
  return rate;
}

// The names espeak-ng itself lists (espeak_ListVoices): each voice's name
// ("Portuguese_(Brazil)") and its language codes ("pt-br"). Called under espeakMutex().
const std::vector<std::string>& listedVoices() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const espeak_VOICE** v = espeak_ListVoices(nullptr); v && *v; ++v) {
      if ((*v)->name && *(*v)->name) out.emplace_back((*v)->name);
      // languages: pairs of (priority byte, NUL-terminated code), ended by a zero byte.
      for (const char* l = (*v)->languages; l && *l;) {
        ++l;  // the priority
        const size_t n = std::strlen(l);
        if (n > 0) out.emplace_back(l, n);
        l += n + 1;
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }();
  return names;
}

// Checks a voice name before espeak-ng ever sees it: espeak_SetVoiceByName
// first tries the name as a file path under its data folder, so
// "../../../etc/passwd" would be read (and then crash espeak). Called under espeakMutex().
void checkVoiceLocked(std::string_view voice, const SourceLocation& where) {
  const bool pathLike = voice.find('/') != std::string_view::npos ||
                        voice.find('\\') != std::string_view::npos ||
                        voice.find("..") != std::string_view::npos;
  const std::string shown = text::excerpt(voice, 80);
  if (voice.empty() || pathLike)
    throw InputError(where, "\"" + shown +
                                "\" is not an espeak-ng voice name: expected a name from espeak-ng's voice "
                                "list such as \"pt-br\" (never a path)");
  initialiseOnce();
  const std::vector<std::string>& names = listedVoices();
  if (std::binary_search(names.begin(), names.end(), voice)) return;
  const auto close = text::closeMatches(voice, names, 3, 3);
  std::string message = "espeak-ng has no voice \"" + shown + "\"";
  if (!close.empty()) message += " (did you mean \"" + text::join(close, "\", \"") + "\"?)";
  message += "; expected a voice name or language code from espeak-ng's voice list, e.g. \"pt-br\"";
  throw InputError(where, message);
}

bool isPauseMnemonic(std::string_view m) {
  return m.empty() || m.front() == '_';
}

}  // namespace

std::vector<std::string> espeakVoiceNames() {
  std::lock_guard lock(espeakMutex());
  initialiseOnce();
  return listedVoices();
}

void checkEspeakVoice(std::string_view voice, const SourceLocation& where) {
  std::lock_guard lock(espeakMutex());
  checkVoiceLocked(voice, where);
}

std::string espeakMnemonic(std::string_view ipa, const SourceLocation& where) {
  const auto& table = ipaToEspeak();
  if (auto it = table.find(ipa); it != table.end()) return it->second;
  throw InputError(where, "the built-in speaker (espeak-ng) has no phoneme for [" + std::string(ipa) +
                              "]; use recordings for this item or change its transcription");
}

std::string espeakPhonemeInput(const std::vector<PhonemicWord>& words, const SourceLocation& where) {
  const auto& inventory = phonetics::Inventory::brazilianPortuguese();
  std::string out = "[[";
  for (size_t w = 0; w < words.size(); ++w) {
    if (w) out += ' ';
    bool stressPending = false;
    for (const PhonemicPhone& p : words[w].phones) {
      stressPending = stressPending || p.stressed;
      const phonetics::PhoneInfo* info = inventory.byIpa(p.ipa);
      if (stressPending && info && info->cls == phonetics::PhoneClass::Vowel) {
        out += '\'';
        stressPending = false;
      }
      out += espeakMnemonic(p.ipa, where);
    }
  }
  return out + "]]";
}

EspeakOutput synthesizeEspeak(std::string_view text, const TtsSettings& settings) {
  std::lock_guard lock(espeakMutex());
  EspeakOutput out;
  out.sampleRate = initialiseOnce();
  checkVoiceLocked(settings.voice, {"", 0, "speech.tts.voice"});
  std::string voice = settings.voice;
  if (!settings.variant.empty()) {
    const bool plain = std::all_of(settings.variant.begin(), settings.variant.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!plain || settings.variant.size() > 32)
      throw InputError({"", 0, "speech.tts.variant"},
                       "\"" + text::excerpt(settings.variant, 40) +
                           "\" is not an espeak-ng variant name: expected letters and digits such as \"f3\"");
    voice += "+" + settings.variant;
  }
  if (espeak_SetVoiceByName(voice.c_str()) != EE_OK)
    throw InputError({"", 0, "speech.tts.voice"},
                     "espeak-ng has no voice \"" + voice + "\" (expected e.g. \"pt-br\")");
  espeak_SetParameter(espeakRATE, settings.rate_wpm, 0);
  espeak_SetParameter(espeakPITCH, settings.pitch, 0);
  Collector collector;
  gCollector = &collector;
  const std::string buffer(text);
  const espeak_ERROR status = espeak_Synth(buffer.c_str(), buffer.size() + 1, 0, POS_CHARACTER, 0,
                                           espeakCHARS_UTF8 | espeakPHONEMES, nullptr, nullptr);
  gCollector = nullptr;
  if (status != EE_OK) throw SystemError("espeak-ng failed to synthesise \"" + buffer + "\"");
  out.samples = std::move(collector.samples);
  out.phonemes = std::move(collector.phonemes);
  return out;
}

std::vector<phonetics::Phone> phonesFromEvents(const EspeakOutput& output) {
  const auto& inventory = phonetics::Inventory::brazilianPortuguese();
  const auto total = static_cast<int64_t>(output.samples.size());
  const double rate = output.sampleRate;
  // Each event's phones (pause: one kPause), then spans shared within runs of equal samples.
  struct Pending {
    int64_t sample;
    std::vector<std::string> phones;
  };
  std::vector<Pending> events;
  for (const EspeakPhonemeEvent& e : output.phonemes) {
    Pending p{std::clamp<int64_t>(e.sample, 0, total), {}};
    if (isPauseMnemonic(e.mnemonic)) {
      p.phones.push_back(phonetics::kPause);
    } else {
      auto expanded = inventory.expand(e.mnemonic, phonetics::AliasScheme::Espeak);
      if (!expanded)
        throw InputError({"espeak-ng", 0, "phonemes"},
                         "espeak-ng spoke phoneme \"" + e.mnemonic + "\", which the inventory does not know");
      for (const phonetics::PhoneInfo* info : *expanded) p.phones.push_back(info->ipa);
    }
    if (!p.phones.empty()) events.push_back(std::move(p));
  }
  std::vector<phonetics::Phone> phones;
  if (events.empty() || events.front().sample > 0)
    phones.push_back({phonetics::kPause, 0.0, (events.empty() ? total : events.front().sample) / rate});
  for (size_t i = 0; i < events.size();) {
    size_t j = i;
    std::vector<std::string> run;
    for (; j < events.size() && events[j].sample == events[i].sample; ++j)
      run.insert(run.end(), events[j].phones.begin(), events[j].phones.end());
    const int64_t end = j < events.size() ? events[j].sample : total;
    const double start_s = events[i].sample / rate, span_s = (end - events[i].sample) / rate;
    for (size_t k = 0; k < run.size(); ++k) {
      const double a = start_s + span_s * static_cast<double>(k) / static_cast<double>(run.size());
      const double b = start_s + span_s * static_cast<double>(k + 1) / static_cast<double>(run.size());
      if (b > a) phones.push_back({run[k], a, b});
    }
    i = j;
  }
  // Adjacent pauses merge into one.
  std::vector<phonetics::Phone> merged;
  for (phonetics::Phone& p : phones) {
    if (!merged.empty() && merged.back().isPause() && p.isPause())
      merged.back().end_s = p.end_s;
    else
      merged.push_back(std::move(p));
  }
  return merged;
}

void compareSpokenPhones(std::string_view itemId, const std::vector<std::string>& asked,
                         const std::vector<phonetics::Phone>& spoken) {
  std::vector<std::string> said;
  for (const phonetics::Phone& p : spoken)
    if (!p.isPause()) said.push_back(p.ipa);
  if (said == asked) return;
  size_t first = 0;
  while (first < said.size() && first < asked.size() && said[first] == asked[first]) ++first;
  throw InputError({"", 0, "items." + std::string(itemId)},
                   "espeak-ng did not speak what was asked (it drops phonemes it does not know): asked [" +
                       text::join(asked, " ") + "], spoken [" + text::join(said, " ") +
                       "]; first difference at phone " + std::to_string(first + 1));
}

namespace {

// Words from the checked phones: word k spans its phones, in order.
std::vector<phonetics::Word> wordsOf(const std::vector<phonetics::Phone>& phones,
                                     const std::vector<PhonemicWord>& asked,
                                     const std::vector<std::string>& labels) {
  std::vector<phonetics::Word> words;
  size_t w = 0, inWord = 0;
  for (const phonetics::Phone& p : phones) {
    if (p.isPause()) continue;
    if (inWord == 0) words.push_back({labels[w], p.start_s, p.end_s});
    words.back().end_s = p.end_s;
    if (++inWord == asked[w].phones.size()) {
      inWord = 0;
      ++w;
    }
  }
  return words;
}

media::AudioBuffer toAudioBuffer(const EspeakOutput& output) {
  media::AudioBuffer audio;
  audio.sampleRate = output.sampleRate;
  audio.channels = 1;
  audio.encoding = media::SampleEncoding::Pcm16;
  audio.pcm.reserve(output.samples.size());
  for (int16_t s : output.samples) audio.pcm.push_back(static_cast<int32_t>(s) * 65536);  // left-justified
  return audio;
}

}  // namespace

SpokenPhrase speakPhrase(const Carrier& carrier, const Item& item, const TtsSettings& settings) {
  std::vector<PhonemicWord> words = carrier.transcription.words;
  words.push_back(item.transcription.words.at(0));
  std::vector<std::string> labels = carrier.words;
  labels.push_back(item.orthography);
  const SourceLocation where{"", item.line, "items." + item.id + ".transcription"};
  const EspeakOutput output = synthesizeEspeak(espeakPhonemeInput(words, where), settings);
  std::vector<std::string> asked;
  for (const PhonemicWord& w : words)
    for (const PhonemicPhone& p : w.phones) asked.push_back(p.ipa);
  SpokenPhrase phrase;
  phrase.transcription.phones = phonesFromEvents(output);
  compareSpokenPhones(item.id, asked, phrase.transcription.phones);
  size_t k = 0;  // carry the asked stress marks over to the spoken phones
  std::vector<bool> stressed;
  for (const PhonemicWord& w : words)
    for (const PhonemicPhone& p : w.phones) stressed.push_back(p.stressed);
  for (phonetics::Phone& p : phrase.transcription.phones)
    if (!p.isPause()) p.stressed = stressed[k++];
  phrase.transcription.words = wordsOf(phrase.transcription.phones, words, labels);
  phrase.transcription.sourceFile = "espeak-ng:" + item.id;
  phrase.audio = toAudioBuffer(output);
  return phrase;
}

void writeSpokenPhrase(const SpokenPhrase& phrase, const std::filesystem::path& dir,
                       std::string_view itemId) {
  std::filesystem::create_directories(dir);
  media::writeWav(dir / (std::string(itemId) + ".wav"), phrase.audio);
  phonetics::writeTextGrid(phrase.transcription, dir / (std::string(itemId) + ".TextGrid"));
}

}  // namespace fala::stimuli
