// The built-in speaker: espeak-ng pt-br through its C API, driven by phoneme
// input ("[[...]]") so each logatome is spoken exactly as transcribed, with
// phone timing from espeak's phoneme events.
//
// espeak-ng silently drops phoneme mnemonics it does not know (and the rest of
// their word), so every synthesis is checked: the phones espeak reports must
// equal the phones asked for, or speakPhrase() throws InputError naming the
// item and both sequences.
//
// Thread safety: espeak-ng keeps its synthesiser in global state. Every call
// into it here holds one process-wide mutex, so these functions may be called
// from any thread, but syntheses run one at a time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fala/media/audio.h"
#include "fala/phonetics/phone.h"
#include "fala/stimuli/protocol.h"

namespace fala::stimuli {

/// The voice names espeak-ng lists (espeak_ListVoices): every voice's name
/// and language codes ("pt-br", "pt", "Portuguese_(Brazil)" …), sorted.
/// SystemError when espeak-ng cannot start.
std::vector<std::string> espeakVoiceNames();

/// InputError at `where` unless `voice` is one of espeakVoiceNames(), with
/// close matches as "did you mean". Anything path-like ('/', '\\', "..") is
/// refused before espeak-ng is asked anything: espeak would read it as a file.
void checkEspeakVoice(std::string_view voice, const SourceLocation& where);

/// The espeak-ng "pt" mnemonic spelling one canonical IPA phone (our table,
/// checked against what espeak-ng 1.51 speaks); InputError at `where` when the
/// phone has none.
std::string espeakMnemonic(std::string_view ipa, const SourceLocation& where);

/// espeak phoneme input for words of IPA phones: "[[ew f'alU p'ap&]]". The
/// primary stress mark goes just before the stressed syllable's vowel, where
/// espeak expects it.
std::string espeakPhonemeInput(const std::vector<PhonemicWord>& words, const SourceLocation& where);

/// One espeakEVENT_PHONEME: the mnemonic and the sample where it starts.
struct EspeakPhonemeEvent {
  std::string mnemonic;
  int64_t sample = 0;
};

/// What espeak-ng produced for one text.
struct EspeakOutput {
  int sampleRate = 0;                        ///< espeak's native rate (22050 Hz)
  std::vector<int16_t> samples;              ///< mono 16-bit
  std::vector<EspeakPhonemeEvent> phonemes;  ///< pauses included ("_", "_:" …)
};

/// Synthesises `text` (espeakCHARS_UTF8 | espeakPHONEMES: "[[...]]" is phoneme
/// input) with the settings' voice, rate and pitch. SystemError when espeak-ng
/// cannot start; InputError (key speech.tts.voice) for a voice that
/// checkEspeakVoice() refuses.
EspeakOutput synthesizeEspeak(std::string_view text, const TtsSettings& settings);

/// Timed IPA phones from espeak's events: event k spans from its sample to the
/// next event's; events at the same sample (and multi-phone mnemonics such as
/// "eU") share their span equally; pause mnemonics become kPause; silence before
/// the first event is a pause. InputError when espeak reports a mnemonic the
/// inventory does not know.
std::vector<phonetics::Phone> phonesFromEvents(const EspeakOutput& output);

/// Throws InputError naming the item and both sequences unless `spoken`
/// (non-pause phones) equals `asked`, phone for phone.
void compareSpokenPhones(std::string_view itemId, const std::vector<std::string>& asked,
                         const std::vector<phonetics::Phone>& spoken);

/// A synthesised carrier phrase with its logatome.
struct SpokenPhrase {
  media::AudioBuffer audio;                ///< 22050 Hz mono 16-bit, as espeak made it
  phonetics::Transcription transcription;  ///< phones and words (carrier words + orthography)
};

/// "<carrier> <item>" spoken by espeak-ng from the transcriptions, checked
/// against what was asked, with a words tier: the carrier's words and the
/// item's orthography.
SpokenPhrase speakPhrase(const Carrier& carrier, const Item& item, const TtsSettings& settings);

/// Writes `<dir>/<item>.wav` and `<dir>/<item>.TextGrid` (phones + words), atomically.
void writeSpokenPhrase(const SpokenPhrase& phrase, const std::filesystem::path& dir, std::string_view itemId);

}  // namespace fala::stimuli
