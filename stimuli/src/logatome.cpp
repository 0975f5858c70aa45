#include "fala/stimuli/logatome.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "fala/core/error.h"
#include "fala/core/text.h"

namespace fala::stimuli {

int64_t secondsToSample(double t_s, int sampleRate, int64_t frames) {
  const double n = std::round(t_s * sampleRate);
  return std::clamp<int64_t>(static_cast<int64_t>(n), 0, frames);
}

namespace {

// Lowercase ASCII, stress marks (ˈ ˌ ') and syllable dots removed: "ˈpapɐ" ~ "papɐ", "PAPA" ~ "papa".
std::string normalised(std::string_view label) {
  std::string out;
  std::string s(text::trim(label));
  for (const char* mark : {"ˈ", "ˌ"})
    for (size_t at = s.find(mark); at != std::string::npos; at = s.find(mark))
      s.erase(at, std::string(mark).size());
  for (char c : s)
    if (c != '\'' && c != '.') out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool matchesItem(const std::string& label, const Item& item) {
  const std::string l = normalised(label);
  return l == normalised(item.id) || l == normalised(item.orthography) ||
         l == normalised(item.transcription.text);
}

Segment toSegment(const phonetics::Word& w, int sampleRate, int64_t frames) {
  Segment s;
  s.start = secondsToSample(w.start_s, sampleRate, frames);
  s.end = secondsToSample(w.end_s, sampleRate, frames);
  s.start_s = static_cast<double>(s.start) / sampleRate;
  s.end_s = static_cast<double>(s.end) / sampleRate;
  return s;
}

}  // namespace

PhraseSegments findPhraseSegments(const phonetics::Transcription& transcription, const Item& item,
                                  LogatomeWordRule rule, int sampleRate, int64_t frames) {
  const SourceLocation where{transcription.sourceFile, 0, "words"};
  std::vector<const phonetics::Word*> words;
  for (const phonetics::Word& w : transcription.words)
    if (!text::trim(w.text).empty()) words.push_back(&w);
  if (words.empty())
    throw InputError(
        where,
        "no words tier (or only empty words): expected a tier \"words\" with the carrier words and "
        "the logatome \"" +
            item.orthography + "\"");
  size_t index = words.size() - 1;
  if (rule == LogatomeWordRule::Match) {
    auto it = std::find_if(words.begin(), words.end(),
                           [&](const phonetics::Word* w) { return matchesItem(w->text, item); });
    if (it == words.end()) {
      std::vector<std::string> labels;
      for (const phonetics::Word* w : words) labels.push_back("\"" + w->text + "\"");
      throw InputError(where, "no word matches item \"" + item.id + "\" (expected its id, orthography \"" +
                                  item.orthography + "\" or transcription \"" + item.transcription.text +
                                  "\"); words are " + text::join(labels, ", "));
    }
    index = static_cast<size_t>(it - words.begin());
  }
  PhraseSegments out;
  out.logatome = toSegment(*words[index], sampleRate, frames);
  const double audioEnd_s = static_cast<double>(frames) / sampleRate;
  if (out.logatome.empty() || words[index]->start_s >= audioEnd_s)
    throw InputError(where, "the logatome word \"" + words[index]->text + "\" (" +
                                std::to_string(words[index]->start_s) + "–" +
                                std::to_string(words[index]->end_s) + " s) lies outside the audio (0–" +
                                std::to_string(audioEnd_s) + " s)");
  if (index > 0) {
    phonetics::Word carrier{"", words.front()->start_s, words[index - 1]->end_s};
    out.carrier = toSegment(carrier, sampleRate, frames);
  }
  return out;
}

}  // namespace fala::stimuli
