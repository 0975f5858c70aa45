#include "fala/stimuli/recordings.h"

#include <algorithm>

#include "fala/core/error.h"

namespace fala::stimuli {

RecordingFiles recordingFiles(const Protocol& protocol, const Item& item) {
  const RecordingsSettings& r = protocol.speech.recordings;
  RecordingFiles files;
  files.audio = r.folderPath / expandItemPattern(r.audio, item.id);
  files.textgrid = r.folderPath / expandItemPattern(r.textgrid, item.id);
  const bool needsVideo = std::any_of(protocol.conditions.begin(), protocol.conditions.end(),
                                      [](const Condition& c) { return c.kind == ConditionKind::Video; });
  if (needsVideo) files.video = r.folderPath / expandItemPattern(r.video, item.id);
  return files;
}

void checkRecordings(const Protocol& protocol) {
  if (protocol.speech.source != SpeechSource::Recordings) return;
  const RecordingsSettings& r = protocol.speech.recordings;
  std::vector<std::string> missing;
  size_t videos = 0;
  for (const Item& item : protocol.items) {
    const RecordingFiles files = recordingFiles(protocol, item);
    const std::string say = " (item \"" + item.id + "\": \"Eu falo " + item.orthography + "\", " +
                            protocol.carrier.transcription.text + " " + item.transcription.text + ")";
    if (!std::filesystem::is_regular_file(files.audio)) missing.push_back(files.audio.string() + say);
    if (!std::filesystem::is_regular_file(files.textgrid)) missing.push_back(files.textgrid.string());
    if (files.video) {
      ++videos;
      if (!std::filesystem::is_regular_file(*files.video)) missing.push_back(files.video->string());
    }
  }
  if (missing.empty()) return;
  std::string message = std::to_string(missing.size()) + " recording file(s) missing from " +
                        r.folderPath.string() + ". Record each item's carrier phrase as a WAV named \"" +
                        r.audio + "\", segment it into a TextGrid named \"" + r.textgrid +
                        "\" with tiers \"phones\" (IPA) and \"words\" (" +
                        (protocol.speech.logatomeWord == LogatomeWordRule::Last
                             ? std::string("the logatome as the last word")
                             : std::string("the logatome labelled with its id or orthography")) +
                        ")";
  if (videos) message += ", and put the speaker's video (with its audio) as \"" + r.video + "\"";
  message += "; {item} is the item id. Missing:";
  for (const std::string& m : missing) message += "\n  " + m;
  throw InputError({protocol.path.string(), r.line, "speech.recordings"}, message);
}

}  // namespace fala::stimuli
