// Entry points of the transcription readers: format detection and dispatch.
#include "fala/phonetics/transcription_io.h"

#include <algorithm>
#include <cctype>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/core/text.h"

#include "reader_common.h"

namespace fala::phonetics {
namespace {

std::string lowerExtension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool looksLikeTextGrid(std::string_view text) {
  return text.substr(0, 400).find("ooTextFile") != std::string_view::npos ||
         text.substr(0, 400).find("ooBinaryFile") != std::string_view::npos;
}

// First line that is not blank or a '#' comment has "number number ...".
bool looksLikeLab(std::string_view text) {
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t nl = std::min(text.find('\n', pos), text.size());
    const auto f = text::splitWhitespace(text.substr(pos, nl - pos));
    pos = nl + 1;
    if (f.empty() || f[0].front() == '#') continue;
    return f.size() >= 2 && detail::parseNumber(f[0]) && detail::parseNumber(f[1]);
  }
  return false;
}

}  // namespace

TranscriptionFormat detectFormat(const std::filesystem::path& name, std::string_view utf8Text) {
  const std::string ext = lowerExtension(name);
  if (ext == ".textgrid") return TranscriptionFormat::TextGrid;
  if (ext == ".lab") return TranscriptionFormat::Lab;
  if (looksLikeTextGrid(utf8Text)) return TranscriptionFormat::TextGrid;
  if (looksLikeLab(utf8Text)) return TranscriptionFormat::Lab;
  return TranscriptionFormat::PhoneDurations;  // .txt .phn .dur and anything else
}

Transcription parseTranscription(std::string_view bytes, const std::string& name,
                                 const ReadOptions& options) {
  const std::string text = detail::decodeText(bytes, name);
  if (text::trim(text).empty())
    throw InputError({name, 0}, "file has only white space: expected a timed transcription");
  TranscriptionFormat format = options.format;
  if (format == TranscriptionFormat::Auto) format = detectFormat(name, text);
  switch (format) {
    case TranscriptionFormat::TextGrid:
      return detail::readTextGrid(text, name, options);
    case TranscriptionFormat::Lab:
      return detail::readLab(text, name, options);
    case TranscriptionFormat::PhoneDurations:
    case TranscriptionFormat::Auto:
      break;
  }
  return detail::readPhoneDurations(text, name, options);
}

Transcription readTranscription(const std::filesystem::path& path, const ReadOptions& options) {
  return parseTranscription(readFile(path), path.string(), options);
}

}  // namespace fala::phonetics
