// Protocol loading: the valid fixture's values, and one test per validation
// error checking the file:line:key of the message.
#include "fala/stimuli/protocol.h"

#include <algorithm>
#include <sstream>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/stimuli/tts.h"

#include "support/test_support.h"

namespace fala::stimuli {
namespace {

std::vector<std::string> fixtureLines() {
  std::istringstream in(readFile(test::fixture("protocols/minimal.toml")));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The fixture with 1-based line `line` replaced by `text` (which may hold several lines).
std::string withLine(int line, const std::string& text) {
  auto lines = fixtureLines();
  lines.at(static_cast<size_t>(line - 1)) = text;
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::string withAppended(const std::string& text) {
  return withLine(1, "# edited\n") + text + "\n";
}

struct Failure {
  std::string file;
  int line = 0;
  std::string key;
  std::string message;
};

// Loads the text from a file (so the real loader runs) and returns the error.
Failure loadError(const std::string& text) {
  static int counter = 0;
  const auto path = test::scratchDir("protocol") / ("variant" + std::to_string(++counter) + ".toml");
  test::writeText(path, text);
  try {
    loadProtocol(path);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    return {e.where().file, e.where().line, e.where().key, e.what()};
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return {};
}

#define EXPECT_ERROR_AT(failure, lineNo, keyPath, fragment)                \
  do {                                                                     \
    const Failure f_ = (failure);                                          \
    EXPECT_EQ(f_.line, lineNo) << f_.message;                              \
    EXPECT_EQ(f_.key, keyPath) << f_.message;                              \
    EXPECT_NE(f_.message.find(fragment), std::string::npos) << f_.message; \
  } while (0)

TEST(Protocol, LoadsTheMinimalFixture) {
  const Protocol p = loadProtocol(test::fixture("protocols/minimal.toml"));
  EXPECT_EQ(p.study.id, "mini");
  EXPECT_EQ(p.study.seed, 42u);
  EXPECT_EQ(p.carrier.words, (std::vector<std::string>{"Eu", "falo"}));
  EXPECT_EQ(p.carrier.transcription.phoneSequence(),
            (std::vector<std::string>{"e", "w", "f", "a", "l", "ʊ"}));
  ASSERT_EQ(p.items.size(), 2u);
  EXPECT_EQ(p.items[1].transcription.phoneSequence(), (std::vector<std::string>{"ʎ", "a", "ʎ", "ɐ"}));
  EXPECT_TRUE(p.items[1].transcription.words[0].phones[0].stressed);
  EXPECT_FALSE(p.items[1].transcription.words[0].phones[2].stressed);
  EXPECT_EQ(p.items[1].line, 16);
  EXPECT_EQ(p.speech.source, SpeechSource::Tts);
  EXPECT_EQ(p.noise.snrs_db, (std::vector<double>{0, -12}));
  EXPECT_EQ(p.levels.policy, LevelPolicy::FixedSpeech);
  EXPECT_EQ(p.levels.peakLimit_dbfs, -1);
  ASSERT_EQ(p.conditions.size(), 2u);
  EXPECT_EQ(p.conditions[1].kind, ConditionKind::TalkingHead);
  EXPECT_EQ(p.conditions[1].width, 640);
  EXPECT_EQ(p.session.noneLabel, "Nenhuma das anteriores");
  EXPECT_EQ(p.hash, sha256File(test::fixture("protocols/minimal.toml")));
  EXPECT_EQ(stimulusFileName(p, p.items[0], -12, p.conditions[0]), "papa_m12_audio.mkv");
}

TEST(Protocol, SnrLabels) {
  EXPECT_EQ(snrLabel(-12), "m12");
  EXPECT_EQ(snrLabel(0), "0");
  EXPECT_EQ(snrLabel(-0.0), "0");
  EXPECT_EQ(snrLabel(6), "6");
  EXPECT_EQ(snrLabel(-4.5), "m4.5");
}

TEST(ProtocolErrors, NotToml) {
  EXPECT_ERROR_AT(loadError(withLine(4, "title = \"unterminated")), 4, "", "not valid TOML");
}

TEST(ProtocolErrors, MissingKey) {
  EXPECT_ERROR_AT(loadError(withLine(5, "")), 2, "study.seed", "missing required key");
}

TEST(ProtocolErrors, MissingTableHeader) {
  // [carrier] header gone: its keys join [study], where they are unknown.
  EXPECT_ERROR_AT(loadError(withLine(7, "")), 8, "study.text", "unknown key");
}

TEST(ProtocolErrors, MissingTable) {
  std::string text;
  int n = 0;
  for (const auto& l : fixtureLines())
    if (++n < 27 || n > 31) text += l + "\n";
  EXPECT_ERROR_AT(loadError(text), 0, "noise", "missing required table [noise]");
}

TEST(ProtocolErrors, WrongType) {
  EXPECT_ERROR_AT(loadError(withLine(5, "seed = \"forty-two\"")), 5, "study.seed",
                  "expected an integer, found a string");
}

TEST(ProtocolErrors, NegativeSeed) {
  EXPECT_ERROR_AT(loadError(withLine(5, "seed = -3")), 5, "study.seed", "non-negative");
}

TEST(ProtocolErrors, UnknownKeyWithSuggestion) {
  EXPECT_ERROR_AT(loadError(withLine(13, "orthografy = \"PAPA\"")), 11, "items[0].orthography",
                  "missing required key");
  EXPECT_ERROR_AT(loadError(withLine(31, "ramp_sec = 0.05")), 31, "noise.ramp_sec",
                  "did you mean \"ramp_s\"");
}

TEST(ProtocolErrors, UnknownTopLevelTable) {
  EXPECT_ERROR_AT(loadError(withAppended("[sesion]\nbreak_every = 3")), 53, "sesion",
                  "did you mean \"session\"");
}

TEST(ProtocolErrors, DuplicateItemId) {
  EXPECT_ERROR_AT(loadError(withLine(17, "id = \"papa\"")), 17, "items[1].id",
                  "duplicate item id \"papa\" (first at line 11)");
}

TEST(ProtocolErrors, BadItemId) {
  EXPECT_ERROR_AT(loadError(withLine(17, "id = \"lha_lha\"")), 17, "items[1].id", "not a valid id");
}

TEST(ProtocolErrors, UnknownPhoneWithSuggestion) {
  const Failure f = loadError(withLine(19, "transcription = \"ˈʎaʎ@\""));
  EXPECT_EQ(f.line, 19) << f.message;
  EXPECT_EQ(f.key, "items[1].transcription") << f.message;
  EXPECT_NE(f.message.find("@"), std::string::npos) << f.message;
}

TEST(ProtocolErrors, ItemOfTwoWords) {
  EXPECT_ERROR_AT(loadError(withLine(19, "transcription = \"ˈʎa ʎɐ\"")), 19, "items[1].transcription",
                  "one word");
}

TEST(ProtocolErrors, CarrierWordCountMismatch) {
  EXPECT_ERROR_AT(loadError(withLine(9, "transcription = \"ewˈfalʊ\"")), 9, "carrier.transcription",
                  "one transcribed word per word");
}

TEST(ProtocolErrors, EmptySnrList) {
  EXPECT_ERROR_AT(loadError(withLine(28, "snrs_db = []")), 28, "noise.snrs_db", "at least one SNR");
}

TEST(ProtocolErrors, DuplicateSnr) {
  EXPECT_ERROR_AT(loadError(withLine(28, "snrs_db = [0, -12, -12.0]")), 28, "noise.snrs_db", "listed twice");
}

TEST(ProtocolErrors, SnrNotANumber) {
  EXPECT_ERROR_AT(loadError(withLine(28, "snrs_db = [0, \"-6\"]")), 28, "noise.snrs_db[1]",
                  "expected a finite number");
}

TEST(ProtocolErrors, RampLongerThanLeadIn) {
  EXPECT_ERROR_AT(loadError(withLine(31, "ramp_s = 0.5")), 31, "noise.ramp_s", "must fit in the lead-in");
}

TEST(ProtocolErrors, UnknownNoiseType) {
  EXPECT_ERROR_AT(loadError(withLine(31, "ramp_s = 0.05\ntype = \"uniform-whit\"")), 32, "noise.type",
                  "did you mean \"uniform-white\"");
}

TEST(ProtocolErrors, BadSpeechSource) {
  EXPECT_ERROR_AT(loadError(withLine(22, "source = \"tape\"")), 22, "speech.source",
                  "is not one of \"tts\", \"recordings\"");
}

TEST(ProtocolErrors, RecordingsWithoutFolder) {
  EXPECT_ERROR_AT(loadError(withLine(22, "source = \"recordings\"")), 21, "speech.recordings",
                  "[speech.recordings]");
}

TEST(ProtocolErrors, RecordingPatternWithoutItem) {
  EXPECT_ERROR_AT(loadError(withAppended("[speech.recordings]\nfolder = \"rec\"\naudio = \"take.wav\"")), 55,
                  "speech.recordings.audio", "must contain {item}");
}

TEST(ProtocolErrors, TtsRateOutOfRange) {
  EXPECT_ERROR_AT(loadError(withLine(25, "rate_wpm = 9000")), 25, "speech.tts.rate_wpm", "[80, 450]");
}

TEST(ProtocolErrors, BadLevelPolicy) {
  EXPECT_ERROR_AT(loadError(withLine(34, "policy = \"fixed-nose\"")), 34, "levels.policy",
                  "did you mean \"fixed-noise\"");
}

TEST(ProtocolErrors, LevelKeyOfTheOtherPolicy) {
  EXPECT_ERROR_AT(loadError(withLine(35, "noise_rms_dbfs = -30")), 35, "levels.noise_rms_dbfs",
                  "unknown key");
}

TEST(ProtocolErrors, PositiveDbfs) {
  EXPECT_ERROR_AT(loadError(withLine(35, "speech_rms_dbfs = 3")), 35, "levels.speech_rms_dbfs", "[-120, 0]");
}

TEST(ProtocolErrors, BadMasterEncoding) {
  EXPECT_ERROR_AT(loadError(withLine(35, "master = \"mp3\"")), 35, "levels.master", "\"pcm24\", \"float32\"");
}

TEST(ProtocolErrors, BadConditionKind) {
  EXPECT_ERROR_AT(loadError(withLine(39, "kind = \"audio\"")), 39, "conditions[0].kind",
                  "did you mean \"audio-only\"");
}

TEST(ProtocolErrors, BadStill) {
  EXPECT_ERROR_AT(loadError(withLine(39, "kind = \"audio-only\"\nstill = \"black\"")), 40,
                  "conditions[0].still", "\"neutral-face\", \"blank\"");
}

TEST(ProtocolErrors, KeyOfAnotherConditionKind) {
  EXPECT_ERROR_AT(loadError(withLine(39, "kind = \"audio-only\"\nfps = 25")), 40, "conditions[0].fps",
                  "unknown key");
}

TEST(ProtocolErrors, BadSize) {
  EXPECT_ERROR_AT(loadError(withLine(45, "size = \"640*480\"")), 45, "conditions[1].size", "WIDTHxHEIGHT");
  EXPECT_ERROR_AT(loadError(withLine(45, "size = \"641x480\"")), 45, "conditions[1].size", "even dimensions");
}

TEST(ProtocolErrors, UnknownVisemeModel) {
  EXPECT_ERROR_AT(loadError(withLine(44, "model = \"cvd\"")), 44, "conditions[1].model",
                  "did you mean \"cdv\"");
}

TEST(ProtocolErrors, UnknownTiming) {
  EXPECT_ERROR_AT(loadError(withLine(44, "model = \"cdv\"\ntiming = \"physiologic\"")), 45,
                  "conditions[1].timing", "did you mean \"physiological\"");
}

TEST(Protocol, TalkingHeadTimingDefaultsToPhysiologicalAndTakesPaper) {
  EXPECT_EQ(loadProtocol(test::fixture("protocols/minimal.toml")).conditions[1].timing, "physiological");
  const auto path = test::scratchDir("protocol-timing") / "paper.toml";
  test::writeText(path, withLine(44, "model = \"cdv\"\ntiming = \"paper\""));
  EXPECT_EQ(loadProtocol(path).conditions[1].timing, "paper");
}

TEST(Protocol, TalkingHeadMsaaDefaultsToFourAndTakesOne) {
  EXPECT_EQ(loadProtocol(test::fixture("protocols/minimal.toml")).conditions[1].msaa, 4);
  const auto path = test::scratchDir("protocol-msaa") / "off.toml";
  test::writeText(path, withLine(44, "model = \"cdv\"\nmsaa = 1"));
  EXPECT_EQ(loadProtocol(path).conditions[1].msaa, 1);
}

TEST(ProtocolErrors, BadMsaa) {
  EXPECT_ERROR_AT(loadError(withLine(44, "model = \"cdv\"\nmsaa = 0")), 45, "conditions[1].msaa", "1");
  EXPECT_ERROR_AT(loadError(withLine(44, "model = \"cdv\"\nmsaa = 2.5")), 45, "conditions[1].msaa",
                  "integer");
}

TEST(ProtocolErrors, DuplicateConditionId) {
  EXPECT_ERROR_AT(loadError(withLine(42, "id = \"audio\"")), 42, "conditions[1].id",
                  "duplicate condition id");
}

TEST(ProtocolErrors, NoConditions) {
  std::string text;
  int n = 0;
  for (const auto& l : fixtureLines()) {
    ++n;
    if (n < 37 || n > 46) text += l + "\n";
  }
  EXPECT_ERROR_AT(loadError(text), 0, "conditions", "missing required array of tables [[conditions]]");
}

TEST(ProtocolErrors, PracticeItemNotAnItem) {
  EXPECT_ERROR_AT(loadError(withLine(48, "practice_items = [\"pipa\"]")), 48, "session.practice_items",
                  "did you mean \"papa\"");
}

TEST(ProtocolErrors, ScheduleUnknownKey) {
  EXPECT_ERROR_AT(loadError(withLine(48, "[session.schedule]\nmax_run_snrs = 2")), 49,
                  "session.schedule.max_run_snrs", "did you mean \"max_run_snr\"");
}

TEST(ProtocolErrors, NamingWithoutCondition) {
  EXPECT_ERROR_AT(loadError(withLine(51, "naming = \"{item}_{snr}.mkv\"")), 51, "output.naming",
                  "must contain {condition}");
}

TEST(ProtocolErrors, NamingWithWrongExtension) {
  EXPECT_ERROR_AT(loadError(withLine(51, "naming = \"{item}_{snr}_{condition}.mp4\"")), 51, "output.naming",
                  "must end with \".mkv\"");
}

// Issue 17, item 1: espeak-ng reads a voice name it does not know as a file
// path (it printed "Bad voice attribute: root:x:0:0:…" and then crashed). The
// name is refused when the protocol is loaded, before espeak-ng sees it.
TEST(ProtocolErrors, VoiceThatIsAPathIsRefused) {
  for (const std::string voice : {"../../../../etc/passwd", "../../../../../../etc/passwd", "/etc/passwd",
                                  "pt/../../x", "..", "lang\\pt"}) {
    const Failure f = loadError(withLine(25, "voice = '" + voice + "'"));
    EXPECT_EQ(f.line, 25) << f.message;
    EXPECT_EQ(f.key, "speech.tts.voice") << f.message;
    EXPECT_NE(f.message.find("not an espeak-ng voice name"), std::string::npos) << f.message;
  }
}

TEST(ProtocolErrors, UnknownVoiceWithSuggestion) {
  EXPECT_ERROR_AT(loadError(withLine(25, "voice = \"pt-bt\"")), 25, "speech.tts.voice",
                  "did you mean \"pt-br\"");
  EXPECT_ERROR_AT(loadError(withLine(25, "voice = \"xx-nowhere\"")), 25, "speech.tts.voice",
                  "espeak-ng has no voice \"xx-nowhere\"");
}

TEST(Protocol, TtsWithoutVoiceKeyTakesTheListedDefault) {
  // Without [speech.tts] the voice is "pt-br" (checked too, and espeak-ng lists it).
  std::string text = withLine(24, "");
  text.erase(text.find("voice = \"pt-br\"\n"), 16);
  const auto path = test::scratchDir("protocol") / "no-tts-table.toml";
  test::writeText(path, text);
  EXPECT_EQ(loadProtocol(path).speech.tts.voice, "pt-br");
}

TEST(Protocol, AcceptedVoicesAreEspeaksOwnList) {
  const std::vector<std::string> names = espeakVoiceNames();
  EXPECT_GT(names.size(), 20u) << "espeak-ng lists dozens of voices";
  for (const std::string wanted : {"pt-br", "pt"})
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), wanted)) << wanted;
  for (const std::string& n : names) {
    EXPECT_EQ(n.find(".."), std::string::npos) << n;
    EXPECT_NO_THROW(checkEspeakVoice(n, {})) << n;  // every listed name is accepted
  }
  // Accepted names really are voices: espeak-ng synthesises with a listed
  // name other than the default.
  TtsSettings settings;
  settings.voice = "pt";
  EXPECT_FALSE(synthesizeEspeak("[[p'ap&]]", settings).samples.empty());
}

// Issue 17, item 7: a 300-character item id gave exit 3 "File name too long".
TEST(ProtocolErrors, ItemIdLongerThanTheMaximum) {
  const Failure f = loadError(withLine(17, "id = \"" + std::string(300, 'a') + "\""));
  EXPECT_EQ(f.line, 17) << f.message;
  EXPECT_EQ(f.key, "items[1].id") << f.message;
  EXPECT_NE(f.message.find("has 300 characters; expected at most 64"), std::string::npos) << f.message;
  EXPECT_LT(f.message.size(), 400u) << "the id is quoted as an excerpt";
  // 64 characters is still an id.
  const auto path = test::scratchDir("protocol") / "id64.toml";
  test::writeText(path, withLine(17, "id = \"" + std::string(64, 'a') + "\""));
  EXPECT_EQ(loadProtocol(path).items[1].id.size(), 64u);
}

// Issue 17, item 7: "{item}{snr}{condition}.mkv" made two stimuli share a file
// ("papa" at 11 dB and "papa1" at 1 dB are both papa11audio.mkv).
TEST(ProtocolErrors, NamingPatternThatMakesTwoFilesShareAName) {
  std::string text = withLine(51, "naming = \"{item}{snr}{condition}.mkv\"");
  text.replace(text.find("id = \"lhalha\""), 13, "id = \"papa1\"");
  text.replace(text.find("snrs_db = [0, -12]"), 18, "snrs_db = [1, 11]");
  const Failure f = loadError(text);
  EXPECT_EQ(f.line, 51) << f.message;
  EXPECT_EQ(f.key, "output.naming") << f.message;
  EXPECT_NE(f.message.find("the same file name \"papa11audio.mkv\""), std::string::npos) << f.message;
  EXPECT_NE(f.message.find("item papa, SNR 11 dB, condition audio"), std::string::npos) << f.message;
  EXPECT_NE(f.message.find("item papa1, SNR 1 dB, condition audio"), std::string::npos) << f.message;
  // The same pattern without a collision (SNRs 0 and −12) loads.
  const auto path = test::scratchDir("protocol") / "tight-naming.toml";
  test::writeText(path, withLine(51, "naming = \"{item}{snr}{condition}.mkv\""));
  EXPECT_NO_THROW(loadProtocol(path));
}

TEST(ProtocolErrors, MissingFile) {
  EXPECT_THROW(loadProtocol(test::scratchDir("protocol") / "absent.toml"), InputError);
}

// Regression (fuzz/protocol_fuzzer): a table header with no key after "[["
// made toml++ 3.3.0 abort on an assertion; now an InputError at its line.
TEST(ProtocolErrors, TomlArrayHeaderWithoutKey) {
  const auto path = test::fixture("protocols/toml_array_header_without_key.toml");
  try {
    loadProtocol(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, path.string());
    EXPECT_EQ(e.where().line, 16) << e.what();
    EXPECT_NE(std::string(e.what()).find("table header needs a key"), std::string::npos) << e.what();
  }
}

// Regression (fuzz/protocol_fuzzer): a non-ASCII character right after a
// closed string made toml++ 3.3.0 reach __builtin_unreachable(); now an
// InputError at its line.
TEST(ProtocolErrors, TomlIpaAfterString) {
  const auto path = test::fixture("protocols/toml_ipa_after_string.toml");
  const std::string text = readFile(path);
  const int line = 1 + static_cast<int>(std::count(
                           text.begin(), text.begin() + static_cast<long>(text.find("naming")), '\n'));
  try {
    loadProtocol(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_NE(std::string(e.what()).find("non-ASCII character outside a string"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fala::stimuli
