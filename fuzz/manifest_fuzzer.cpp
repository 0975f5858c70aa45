// libFuzzer target for the stimulus-set manifest reader of sessions
// (experiment::openStimulusSet: manifest.json against the set's protocol.toml,
// then every stimulus entry). Each input is written as manifest.json into a
// private folder holding a fixed valid protocol.toml; "@PROTOCOL_SHA256@" in
// the input is replaced by that protocol's hash so that mutations get past
// the hash check, and "@MANIFEST_SHA256@" by the manifest's own hash
// (the set-folder check's first test). The stimulus files themselves are not read (verifyFiles =
// false): the target is the parser, not the file system. A fala::Error is the
// expected outcome for bad input; anything else (a crash, a sanitizer report,
// another exception) is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/experiment/study_loader.h"
#include "fala/stimuli/manifest.h"

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kProtocol =
    R"(# The protocol of the manifest fuzzer's set (tests/fixtures/protocols/minimal.toml).
[study]
id = "mini"
title = "Two logatomes"
seed = 42

[carrier]
text = "Eu falo"
transcription = "ew ˈfalʊ"

[[items]]
id = "papa"
orthography = "PAPA"
transcription = "ˈpapɐ"

[[items]]
id = "lhalha"
orthography = "LHALHA"
transcription = "ˈʎaʎɐ"

[speech]
source = "tts"

[speech.tts]
voice = "pt-br"

[noise]
snrs_db = [0, -12]
lead_in_s = 0.3
lead_out_s = 0.3
ramp_s = 0.05

[levels]
policy = "fixed-speech"
speech_rms_dbfs = -30

[[conditions]]
id = "audio"
kind = "audio-only"

[session]
practice_items = ["papa"]

[output]
naming = "{item}_{snr}_{condition}.mkv"
)";

constexpr std::string_view kPlaceholder = "@PROTOCOL_SHA256@";
// The manifest's own hash (stimuli::manifestContentHash), so that inputs get
// past the set-folder check's first test and reach the entries and the loader.
constexpr std::string_view kSelfPlaceholder = "@MANIFEST_SHA256@";

void replaceAll(std::string& text, std::string_view from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

void writeBytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) __builtin_trap();  // the fuzzer's own folder: not the parser's fault
}

fs::path setFolder() {
  return fs::temp_directory_path() / ("fala-manifest-fuzzer-" + std::to_string(getpid()));
}

void removeSetFolder() {
  std::error_code ec;
  fs::remove_all(setFolder(), ec);
}

fs::path makeSetFolder() {
  const fs::path dir = setFolder();
  fs::create_directories(dir);
  writeBytes(dir / "protocol.toml", kProtocol);
  std::atexit(removeSetFolder);
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fs::path dir = makeSetFolder();
  static const std::string hash = fala::sha256Hex(kProtocol);
  std::string manifest(reinterpret_cast<const char*>(data), size);
  replaceAll(manifest, kPlaceholder, hash);
  if (manifest.find(kSelfPlaceholder) != std::string::npos) {
    try {  // the placeholder's value does not enter the hash (the self-hash key is left out)
      replaceAll(manifest, kSelfPlaceholder, fala::stimuli::manifestContentHash(manifest));
    } catch (const fala::Error&) {  // not a JSON object: the loader refuses it as it stands
    }
  }
  writeBytes(dir / "manifest.json", manifest);
  try {
    const auto info = fala::experiment::openStimulusSet(dir, false);
    if (info.spec.info.protocolHash != hash) __builtin_trap();
  } catch (const fala::Error&) {
  }
  return 0;
}
