// The energy detector of onset.h.
#include "fala/recordings/onset.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fala/core/error.h"
#include "fala/recordings/mfcc.h"

namespace fala::recordings {
namespace {

// Share of the energy above `from_hz` in the 10-ms frame starting at `first`.
double highShare(std::span<const double> x, int rate, int64_t first, int64_t length, double from_hz) {
  size_t size = 1;
  while (size < static_cast<size_t>(length)) size <<= 1;
  std::vector<double> re(size, 0.0), im(size, 0.0);
  for (int64_t n = 0; n < length; ++n) {
    const int64_t at = first + n;
    if (at >= 0 && at < static_cast<int64_t>(x.size()))
      re[static_cast<size_t>(n)] = x[static_cast<size_t>(at)];
  }
  fft(re, im);
  double all = 0, high = 0;
  for (size_t k = 1; k <= size / 2; ++k) {
    const double e = re[k] * re[k] + im[k] * im[k];
    all += e;
    if (static_cast<double>(k) * rate / static_cast<double>(size) >= from_hz) high += e;
  }
  return all > 0 ? high / all : 0.0;
}

std::string seconds(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f s", t);
  return buffer;
}

}  // namespace

TakeTiming findTakeTiming(std::span<const double> x, int rate, const std::string& name,
                          const OnsetOptions& o) {
  const auto frame = std::max<int64_t>(1, std::lround(o.frame_s * rate));
  const auto hop = std::max<int64_t>(1, std::lround(o.hop_s * rate));
  const auto total = static_cast<int64_t>(x.size());
  if (total < frame)
    throw InputError({name, 0, ""}, "the take is shorter than 10 ms: there is no speech in it");
  std::vector<double> level;
  for (int64_t first = 0; first + frame <= total; first += hop) {
    double sum = 0;
    for (int64_t n = first; n < first + frame; ++n)
      sum += x[static_cast<size_t>(n)] * x[static_cast<size_t>(n)];
    level.push_back(10 * std::log10(sum / static_cast<double>(frame) + 1e-12));
  }
  TakeTiming timing;
  std::vector<double> sorted = level;
  std::sort(sorted.begin(), sorted.end());
  timing.floor_db = sorted[sorted.size() / 10];
  const double peak_db = sorted.back();
  timing.threshold_db = std::max(timing.floor_db + o.aboveFloor_db, peak_db - o.belowPeak_db);
  if (peak_db < timing.floor_db + o.aboveFloor_db)
    throw InputError({name, 0, ""},
                     "no speech found: the take's loudest 10 ms are " +
                         std::to_string(static_cast<int>(std::lround(peak_db - timing.floor_db))) +
                         " dB above its noise floor (at least " +
                         std::to_string(static_cast<int>(o.aboveFloor_db)) +
                         " dB expected): is it silent, or only noise?");
  const auto frameStart = [&](size_t i) { return static_cast<double>(static_cast<int64_t>(i) * hop) / rate; };
  const auto frameEnd = [&](size_t i) { return frameStart(i) + static_cast<double>(frame) / rate; };
  // Events: runs of active frames, joined across gaps shorter than join_s.
  struct Run {
    size_t first, last;
  };
  std::vector<Run> runs;
  for (size_t i = 0; i < level.size(); ++i) {
    if (level[i] < timing.threshold_db) continue;
    if (!runs.empty() && frameStart(i) - frameEnd(runs.back().last) < o.join_s)
      runs.back().last = i;
    else
      runs.push_back({i, i});
  }
  for (const Run& r : runs) {
    Event e;
    e.start_s = frameStart(r.first);
    e.end_s = frameEnd(r.last);
    size_t loudest = r.first;
    for (size_t i = r.first; i <= r.last; ++i)
      if (level[i] > level[loudest]) loudest = i;
    e.rise_s = frameStart(loudest) - frameStart(r.first);
    const int64_t from = static_cast<int64_t>(r.first) * hop,
                  to = std::min(total, static_cast<int64_t>(r.last) * hop + frame);
    int64_t peakAt = from;
    for (int64_t n = from; n < to; ++n)
      if (std::abs(x[static_cast<size_t>(n)]) > std::abs(x[static_cast<size_t>(peakAt)])) peakAt = n;
    e.peak_s = static_cast<double>(peakAt) / rate;
    e.highShare = highShare(x, rate, static_cast<int64_t>(loudest) * hop, frame, o.clapHighFrom_hz);
    e.clap = e.end_s - e.start_s <= o.clapMaxDuration_s && e.rise_s <= o.clapMaxRise_s &&
             e.highShare >= o.clapHighShare;
    timing.events.push_back(e);
  }
  // The speech: events after the last clap that precedes the first speech event.
  size_t firstSpeech = timing.events.size();
  for (size_t i = 0; i < timing.events.size(); ++i) {
    const Event& e = timing.events[i];
    if (e.clap) {
      timing.clap = e;
      continue;
    }
    if (e.end_s - e.start_s > o.speechMinDuration_s) {
      firstSpeech = i;
      break;
    }
  }
  if (firstSpeech == timing.events.size())
    throw InputError({name, 0, ""},
                     std::string("no speech found: ") +
                         (timing.clap ? "a clap at " + seconds(timing.clap->peak_s) + " but " : "") +
                         "no sound longer than 100 ms above the threshold (" +
                         std::to_string(static_cast<int>(std::lround(timing.threshold_db))) + " dBFS)");
  const Event& speech = timing.events[firstSpeech];
  timing.speechStart_s = speech.start_s;
  const double quietFrom = timing.clap ? timing.clap->end_s : 0.0;
  if (speech.start_s - quietFrom < o.quietBefore_s)
    throw InputError({name, 0, ""},
                     "no carrier onset: the speech is already loud at " + seconds(speech.start_s) +
                         (timing.clap ? ", right after the clap" : ", the start of the take") +
                         " (at least 100 ms of quiet before \"Eu falo\" expected: record a lead-in, "
                         "or a clap then a pause, before each take)");
  timing.speechEnd_s = speech.end_s;
  for (size_t i = firstSpeech + 1; i < timing.events.size(); ++i)
    if (!timing.events[i].clap && timing.events[i].end_s - timing.events[i].start_s > o.speechMinDuration_s)
      timing.speechEnd_s = timing.events[i].end_s;
  return timing;
}

}  // namespace fala::recordings
