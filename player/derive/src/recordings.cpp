// Pairs of tracks and transcriptions in a folder, read and checked (docs/derive.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "fala/core/error.h"
#include "fala/derive/derive.h"
#include "fala/phonetics/transcription_io.h"

namespace fala::derive {
namespace {

constexpr double kAnticipation_s = 0.15;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

}  // namespace

std::vector<std::pair<std::filesystem::path, std::filesystem::path>> findRecordings(
    const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir))
    throw InputError({dir.string(), 0, ""}, "not a folder: expected a folder of tracks and transcriptions");
  std::vector<fs::path> csvs, others;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    (lower(e.path().extension().string()) == ".csv" ? csvs : others).push_back(e.path());
  }
  std::sort(csvs.begin(), csvs.end());
  if (csvs.empty())
    throw InputError({dir.string(), 0, ""},
                     "no tracks: expected <name>.csv files with <name>.TextGrid beside them");
  std::vector<std::pair<fs::path, fs::path>> out;
  for (const auto& csv : csvs) {
    std::vector<fs::path> match;
    for (const auto& o : others) {
      const std::string ext = lower(o.extension().string());
      if (o.stem() == csv.stem() && (ext == ".textgrid" || ext == ".lab" || ext == ".txt"))
        match.push_back(o);
    }
    std::sort(match.begin(), match.end());
    if (match.empty())
      throw InputError({csv.string(), 0, ""}, "no transcription for these tracks: expected " +
                                                  csv.stem().string() +
                                                  ".TextGrid (or .lab, .txt) beside it");
    out.emplace_back(csv, match.front());
  }
  return out;
}

Recording readRecording(const std::filesystem::path& tracksFile, const std::filesystem::path& transcription,
                        const DeriveOptions& options) {
  Recording rec;
  rec.tracksFile = tracksFile;
  rec.transcriptionFile = transcription;
  rec.tracks = readTracks(tracksFile, options.tracks);
  rec.transcription = phonetics::readTranscription(transcription);
  const auto& tr = rec.tracks;
  const auto& tx = rec.transcription;
  const std::string tf = transcription.string();
  if (tx.phones.empty()) throw InputError({tf, 0, ""}, "no phones");
  // The transcription must cover the tracks and stay within them (one sample + 10 ms slack).
  const double slack = 1.0 / tr.rate_hz + 0.010;
  const std::string spans = "the transcription spans " + fmt(tx.start_s()) + "-" + fmt(tx.end_s()) +
                            " s, the tracks " + tracksFile.string() + " " + fmt(tr.t0_s) + "-" +
                            fmt(tr.end_s()) + " s";
  if (tx.start_s() > tr.t0_s + slack || tx.end_s() < tr.end_s() - slack)
    throw InputError({tf, 0, ""}, "the transcription does not cover the tracks: " + spans);
  if (tx.start_s() < tr.t0_s - slack || tx.end_s() > tr.end_s() + slack)
    throw InputError({tf, 0, ""}, "phones outside the tracks (no motion measured for them): " + spans);
  // The rest posture: --rest, else the leading pause (§V: mouth closed at t0).
  if (options.rest) {
    rec.rest0_s = options.rest->first;
    rec.rest1_s = options.rest->second;
  } else {
    if (!tx.phones.front().isPause())
      throw InputError({tf, tx.phones.front().sourceLine, tx.phones.front().ipa},
                       "no leading pause to take the rest posture from; give --rest START,END (s)");
    // The leading pause without its last kAnticipation_s: the articulators
    // start towards the first target before its acoustic onset (§IV, Fig. 4).
    rec.rest0_s = tx.phones.front().start_s;
    rec.rest1_s = std::max(rec.rest0_s + 0.5 * tx.phones.front().duration_s(),
                           tx.phones.front().end_s - kAnticipation_s);
  }
  rec.rest0_s = std::max(rec.rest0_s, tr.t0_s);
  rec.rest1_s = std::min(rec.rest1_s, tr.end_s());
  if (rec.rest1_s - rec.rest0_s < 2.0 / tr.rate_hz)
    throw InputError(
        {tracksFile.string(), 0, "rest"},
        "the rest interval " + fmt(rec.rest0_s) + "-" + fmt(rec.rest1_s) + " s holds fewer than 2 samples");
  removeHeadMotion(rec.tracks, rec.rest0_s, rec.rest1_s, options.tracks);
  for (const Gap& g : rec.tracks.gaps) {
    if (g.interpolated) continue;
    if (g.start_s <= rec.rest1_s && g.start_s + g.duration_s >= rec.rest0_s)
      throw InputError({tracksFile.string(), 0, g.what},
                       "a run of " +
                           std::to_string(static_cast<long>(std::lround(g.duration_s * tr.rate_hz))) +
                           " missing samples (" + fmt(g.duration_s) + " s from " + fmt(g.start_s) + " s, " +
                           "longer than the " + fmt(options.tracks.maxInterpolatedGap_s) +
                           " s that are interpolated) inside the rest interval " + fmt(rec.rest0_s) + "-" +
                           fmt(rec.rest1_s) + " s: the rest posture cannot be measured");
  }
  for (int p = 0; p < 4; ++p) {
    glm::dvec3 sum(0.0);
    int n = 0;
    for (size_t k = 0; k < rec.tracks.size(); ++k) {
      const double t = rec.tracks.time(k);
      if (t < rec.rest0_s || t > rec.rest1_s) continue;
      sum += rec.tracks.points[k][p];
      ++n;
    }
    rec.restPosition[p] = sum / double(n);
  }
  return rec;
}

}  // namespace fala::derive
