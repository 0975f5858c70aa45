// The analysis input: one record per answered trial, from a tidy CSV (and,
// once the sessions store exists, from its SQLite database — readTrials()
// dispatches on the file type, so a reader is one more entry there).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fala::analysis {

/// One trial. Required: subject, condition, snr_db, item, correct.
struct Trial {
  std::string subject;
  std::string condition;  ///< e.g. "A" (audio only), "AV" (real video), "TH" (talking head)
  double snr_db = 0.0;    ///< signal-to-noise ratio over the logatome segment, dB
  std::string item;       ///< the presented logatome, e.g. "papɐ"
  bool correct = false;
  std::string response;  ///< the chosen logatome or "none"; empty when the input has no response column
  std::string session;   ///< optional
  std::optional<double> rt_ms;  ///< optional response time, milliseconds
  int line = 0;                 ///< where the trial was read (1-based line of the input; 0 = generated)
};

struct TrialSet {
  std::vector<Trial> trials;
  std::string source;        ///< path or a description ("simulated, seed 7")
  bool hasResponse = false;  ///< every trial carries a response
};

/// The columns of the sessions issue's export; required ones are marked in the docs.
inline constexpr std::string_view kRequiredColumns[] = {"subject", "condition", "snr_db", "item", "correct"};

/// Parses a trials CSV (header + rows, RFC 4180). Required columns: subject,
/// condition, snr_db, item, correct (0/1, also true/false); optional: response,
/// session, rt_ms; other columns are ignored. Throws InputError naming the file,
/// the line and the column of the first bad field.
TrialSet parseTrialsCsv(std::string_view text, const std::string& file);

/// Reads a trials file, choosing the reader by its type (".csv"; other
/// extensions are rejected with a message naming the supported ones).
TrialSet readTrials(const std::filesystem::path& path);

/// Writes trials as a CSV with the columns of the sessions issue's export
/// (subject,session,trial,stimulus,item,condition,snr_db,response,correct,rt_ms).
std::string trialsToCsv(const TrialSet& set);

}  // namespace fala::analysis
