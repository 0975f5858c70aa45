// The prepare pipeline (prepare.h): raw takes → the recordings folder.
#include "fala/recordings/prepare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/media/audio.h"
#include "fala/media/clip.h"
#include "fala/media/clip_reader.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/stimuli/tts.h"

namespace fala::recordings {
namespace {

// The features reach 6000 Hz × the largest warp (1.25): 7.5 kHz needs 15 kHz; 16 kHz is the usual rate above.
constexpr int kMinSampleRate = 16000;
// One carrier phrase per take: longer speech is several takes, or talk before the phrase.
constexpr double kMaxSpeech_s = 15.0;

bool isSoundFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".wav" || ext == ".flac" || ext == ".ogg" || ext == ".aif" || ext == ".aiff" || ext == ".w64";
}

std::string seconds(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f s", t);
  return buffer;
}

// The protocol's video condition (all video conditions must share size and rate: one video per item).
const stimuli::Condition* videoCondition(const stimuli::Protocol& p) {
  const stimuli::Condition* first = nullptr;
  for (const stimuli::Condition& c : p.conditions) {
    if (c.kind != stimuli::ConditionKind::Video) continue;
    if (!first) {
      first = &c;
    } else if (c.width != first->width || c.height != first->height || c.fps != first->fps) {
      throw InputError(
          {p.path.string(), c.line, "conditions." + c.id},
          "video conditions \"" + first->id + "\" and \"" + c.id +
              "\" differ in size or frame rate; prepare writes one video per item, so they must agree");
    }
  }
  return first;
}

media::AudioBuffer slice(const media::AudioBuffer& a, int64_t from, int64_t to) {
  media::AudioBuffer out = a;
  const auto channels = static_cast<size_t>(a.channels);
  const auto first = static_cast<ptrdiff_t>(static_cast<size_t>(from) * channels);
  const auto last = static_cast<ptrdiff_t>(static_cast<size_t>(to) * channels);
  if (a.isFloat())
    out.fp.assign(a.fp.begin() + first, a.fp.begin() + last);
  else
    out.pcm.assign(a.pcm.begin() + first, a.pcm.begin() + last);
  return out;
}

media::AudioBuffer soundTrack(const std::filesystem::path& video, const std::string& why) {
  media::ClipReader reader(video);  // InputError naming the file when FFmpeg cannot read it
  if (!reader.info().hasAudio)
    throw InputError({video.string(), 0, ""}, "the video has no sound track: " + why);
  return reader.readAudio();
}

// Writes the cut video: output frame k shows the latest source frame at or before from_s + k / fps.
int64_t writeVideo(const std::filesystem::path& source, const std::filesystem::path& target,
                   const stimuli::Condition& cond, double from_s, const media::AudioBuffer& audio,
                   TakeReport& report) {
  media::ClipReader reader(source);
  const media::ClipInfo& info = reader.info();
  report.video = planConversion(info.width, info.height, cond.width, cond.height);
  report.sourceFps = info.fps.fps();
  report.targetFps = cond.fps;
  FrameConverter converter(*report.video);
  media::VideoFormat format;
  format.width = cond.width;
  format.height = cond.height;
  format.fps = media::FrameRate::fromDouble(cond.fps);
  media::ClipWriter writer(target, format, audio);
  media::VideoFrame current, next;
  if (!reader.nextFrame(current)) throw InputError({source.string(), 0, ""}, "the video has no frames");
  bool haveNext = reader.nextFrame(next);
  int64_t shown = -1;
  for (int64_t k = 0; k < writer.framesExpected(); ++k) {
    const double t = from_s + format.fps.frameTime_s(k);
    while (haveNext && next.pts_s <= t + 1e-9) {
      std::swap(current, next);
      haveNext = reader.nextFrame(next);
    }
    if (current.index == shown) {
      writer.repeatFrame();
    } else {
      writer.writeFrame(converter.convert(current.rgba));
      shown = current.index;
    }
  }
  writer.finish();
  return writer.framesWritten();
}

}  // namespace

std::string TakeReport::describe() const {
  std::string out = raw.itemId + ": ";
  out += raw.audio ? raw.audio->filename().string() : raw.video->filename().string();
  if (raw.audio && raw.video) out += " + " + raw.video->filename().string();
  out += timing.clap ? "; clap at " + seconds(timing.clap->peak_s) : "; no clap";
  out += "; carrier onset " + seconds(timing.speechStart_s) + ", speech ends " + seconds(timing.speechEnd_s);
  if (videoOffset_s) out += "; video " + seconds(*videoOffset_s) + " behind the sound (claps)";
  out += "; cut " + seconds(cutFrom_s) + " to " + seconds(cutTo_s);
  if (video) {
    char rate[96];
    std::snprintf(rate, sizeof rate,
                  "; %.3f fps to %.3f fps (latest frame at or before each output frame), %lld frames",
                  sourceFps, targetFps, static_cast<long long>(framesWritten));
    out += "; video " + video->describe() + rate;
  } else if (raw.video) {
    out += "; no video condition in the protocol: video not written";
  }
  char cost[48];
  std::snprintf(cost, sizeof cost, "; aligned (DTW cost %.2f)", alignmentCost);
  return out + cost;
}

std::vector<RawTake> findRawTakes(const stimuli::Protocol& protocol, const std::filesystem::path& rawDir) {
  if (!std::filesystem::is_directory(rawDir))
    throw InputError({rawDir.string(), 0, ""}, "not a folder: expected the folder of the raw takes");
  std::map<std::string, RawTake> byItem;
  std::vector<std::string> problems;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(rawDir))
    if (entry.is_regular_file() && entry.path().filename().string().front() != '.')
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& f : files) {
    const std::string id = f.stem().string();
    if (!protocol.findItem(id)) {
      problems.push_back(f.string() + ": no text for this take: the protocol has no item \"" + id +
                         "\" (name each take <item id>.<extension>)");
      continue;
    }
    RawTake& take = byItem[id];
    take.itemId = id;
    auto& slot = isSoundFile(f) ? take.audio : take.video;
    if (slot)
      problems.push_back(f.string() + ": a second " + (isSoundFile(f) ? "sound file" : "video") +
                         " for item \"" + id + "\" (the first is " + slot->filename().string() +
                         "): keep one take per item");
    else
      slot = f;
  }
  const bool needVideo = videoCondition(protocol) != nullptr;
  std::vector<RawTake> takes;
  for (const stimuli::Item& item : protocol.items) {
    auto it = byItem.find(item.id);
    if (it == byItem.end()) {
      problems.push_back("item \"" + item.id + "\" (\"" + protocol.carrier.text + " " + item.orthography +
                         "\"): no take in " + rawDir.string());
      continue;
    }
    if (needVideo && !it->second.video)
      problems.push_back("item \"" + item.id + "\": the protocol has a video condition, but there is only " +
                         it->second.audio->filename().string() + " (no video)");
    takes.push_back(it->second);
  }
  if (!problems.empty()) {
    std::string message = std::to_string(problems.size()) + " problem(s) with the raw takes:";
    for (const std::string& p : problems) message += "\n  " + p;
    throw InputError({rawDir.string(), 0, ""}, message);
  }
  return takes;
}

std::vector<TakeReport> prepareRecordings(const stimuli::Protocol& protocol,
                                          const std::filesystem::path& rawDir,
                                          const std::filesystem::path& outDir, const PrepareOptions& o,
                                          const std::function<void(const TakeReport&)>& progress) {
  const std::vector<RawTake> takes = findRawTakes(protocol, rawDir);
  const stimuli::Condition* cond = videoCondition(protocol);
  const stimuli::RecordingsSettings& patterns = protocol.speech.recordings;
  std::filesystem::create_directories(outDir);
  std::vector<TakeReport> reports;
  std::string log;
  for (const RawTake& raw : takes) {
    TakeReport r;
    r.raw = raw;
    const stimuli::Item& item = *protocol.findItem(raw.itemId);
    const std::filesystem::path speechFile = raw.audio ? *raw.audio : *raw.video;
    const media::AudioBuffer audio =
        raw.audio ? media::readAudio(*raw.audio)
                  : soundTrack(*raw.video, "record the take with sound, or put its sound beside it as " +
                                               raw.itemId + ".wav (with a clap in both)");
    if (audio.sampleRate < kMinSampleRate)
      throw InputError({speechFile.string(), 0, ""},
                       "the sound is sampled at " + std::to_string(audio.sampleRate) +
                           " Hz; the aligner needs at least " + std::to_string(kMinSampleRate) +
                           " Hz (record at 44.1 or 48 kHz)");
    const std::vector<double> mono = audio.mono();
    r.timing = findTakeTiming(mono, audio.sampleRate, speechFile.string(), o.onset);
    if (r.timing.speechEnd_s - r.timing.speechStart_s > kMaxSpeech_s)
      throw InputError({speechFile.string(), 0, ""},
                       "the speech lasts from " + seconds(r.timing.speechStart_s) + " to " +
                           seconds(r.timing.speechEnd_s) +
                           ": one carrier phrase (a few seconds) expected per take");
    if (raw.audio && raw.video && cond) {
      const std::string why = "a separate sound file is synchronised to the video by a clap in both";
      const media::AudioBuffer camera = soundTrack(*raw.video, why);
      const std::vector<double> cameraMono = camera.mono();
      const TakeTiming cameraTiming =
          findTakeTiming(cameraMono, camera.sampleRate, raw.video->string(), o.onset);
      if (!r.timing.clap) throw InputError({raw.audio->string(), 0, ""}, "no clap found: " + why);
      if (!cameraTiming.clap)
        throw InputError({raw.video->string(), 0, ""}, "no clap found in its sound track: " + why);
      r.videoOffset_s = r.timing.clap->peak_s - cameraTiming.clap->peak_s;
    }
    double from = std::max(0.0, r.timing.speechStart_s - o.preroll_s);
    if (r.timing.clap)
      from = std::max(from, r.timing.clap->end_s + 0.5 * (r.timing.speechStart_s - r.timing.clap->end_s));
    from = std::min(from, r.timing.speechStart_s);
    const double to = std::min(audio.duration_s(), r.timing.speechEnd_s + o.postroll_s);
    const auto a = static_cast<int64_t>(std::floor(from * audio.sampleRate));
    const auto b = std::max(a + 1, static_cast<int64_t>(std::llround(to * audio.sampleRate)));
    r.cutFrom_s = static_cast<double>(a) / audio.sampleRate;
    r.cutTo_s = static_cast<double>(b) / audio.sampleRate;
    const media::AudioBuffer cut = slice(audio, a, b);
    const std::vector<double> cutMono = cut.mono();
    const stimuli::SpokenPhrase reference = stimuli::speakPhrase(protocol.carrier, item, protocol.speech.tts);
    const AlignResult aligned = alignToReference(
        reference.audio.mono(), reference.audio.sampleRate, reference.transcription, cutMono, cut.sampleRate,
        r.timing.speechStart_s - r.cutFrom_s, r.timing.speechEnd_s - r.cutFrom_s, o.align);
    r.alignmentCost = aligned.cost;
    phonetics::Transcription text = aligned.transcription;
    text.sourceFile = speechFile.string();
    const std::filesystem::path wav = outDir / stimuli::expandItemPattern(patterns.audio, item.id);
    const std::filesystem::path grid = outDir / stimuli::expandItemPattern(patterns.textgrid, item.id);
    media::writeWav(wav, cut);
    phonetics::writeTextGrid(text, grid);
    r.written = {wav, grid};
    if (cond && raw.video) {
      const std::filesystem::path clip = outDir / stimuli::expandItemPattern(patterns.video, item.id);
      r.framesWritten =
          writeVideo(*raw.video, clip, *cond, r.cutFrom_s - r.videoOffset_s.value_or(0.0), cut, r);
      r.written.push_back(clip);
    }
    log += r.describe() + "\n";
    if (progress) progress(r);
    reports.push_back(std::move(r));
  }
  writeFileAtomic(outDir / "prepare-log.txt", log);
  return reports;
}

}  // namespace fala::recordings
