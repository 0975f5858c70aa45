// Long-format Praat TextGrid writer: a "phones" tier (IPA, pauses as empty
// text) and, when the transcription has words, a "words" tier whose gaps are
// empty intervals (Praat's interval tiers must cover the whole extent).
#include <cstdio>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/phonetics/transcription_io.h"

namespace fala::phonetics {
namespace {

struct Interval {
  double start_s, end_s;
  std::string text;
};

// %.17g: enough digits that reading the text gives back the same double.
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void writeTier(std::string& out, int index, const std::string& name, double xmin, double xmax,
               const std::vector<Interval>& intervals) {
  out += "    item [" + std::to_string(index) + "]:\n";
  out += "        class = \"IntervalTier\" \n";
  out += "        name = " + quoted(name) + " \n";
  out += "        xmin = " + num(xmin) + " \n";
  out += "        xmax = " + num(xmax) + " \n";
  out += "        intervals: size = " + std::to_string(intervals.size()) + " \n";
  for (size_t i = 0; i < intervals.size(); ++i) {
    out += "        intervals [" + std::to_string(i + 1) + "]:\n";
    out += "            xmin = " + num(intervals[i].start_s) + " \n";
    out += "            xmax = " + num(intervals[i].end_s) + " \n";
    out += "            text = " + quoted(intervals[i].text) + " \n";
  }
}

std::vector<Interval> wordIntervals(const Transcription& t) {
  std::vector<Interval> out;
  double cursor = t.start_s();
  for (const Word& w : t.words) {
    if (w.start_s > cursor) out.push_back({cursor, w.start_s, ""});
    out.push_back({w.start_s, w.end_s, w.text});
    cursor = w.end_s;
  }
  if (t.end_s() > cursor) out.push_back({cursor, t.end_s(), ""});
  return out;
}

}  // namespace

std::string formatTextGrid(const Transcription& t) {
  if (t.phones.empty()) throw InputError({t.sourceFile, 0}, "cannot write a TextGrid without phones");
  const double xmin = t.start_s(), xmax = t.end_s();
  std::vector<Interval> phones;
  for (const Phone& p : t.phones) phones.push_back({p.start_s, p.end_s, p.isPause() ? "" : p.ipa});
  const bool words = !t.words.empty();
  std::string out = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n";
  out += "xmin = " + num(xmin) + " \nxmax = " + num(xmax) + " \ntiers? <exists> \n";
  out += "size = " + std::to_string(words ? 2 : 1) + " \nitem []: \n";
  writeTier(out, 1, "phones", xmin, xmax, phones);
  if (words) writeTier(out, 2, "words", xmin, xmax, wordIntervals(t));
  return out;
}

void writeTextGrid(const Transcription& transcription, const std::filesystem::path& path) {
  writeFileAtomic(path, formatTextGrid(transcription));
}

}  // namespace fala::phonetics
