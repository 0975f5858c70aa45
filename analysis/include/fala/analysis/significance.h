// Paired significance tests of each condition against the reference per SNR:
// the primary tests respect the clustering of trials within subjects (one
// value per subject); the supplementary trial-level tests do not, and say so.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fala/analysis/design.h"

namespace fala::analysis {

struct TestResult {
  double statistic = 0.0;
  std::optional<double> p;   ///< none when the test is undefined (no non-zero differences, constant data)
  std::optional<double> df;  ///< t test
  std::string method;        ///< "exact", "normal approximation (tie + continuity corrected)", …
  int n = 0;                 ///< pairs used (after dropping zeros for the Wilcoxon test)
  double estimate = 0.0;     ///< mean difference (t), or discordant pairs b + c (McNemar, binomial)
};

/// Wilcoxon signed-rank test of paired differences, as R's wilcox.test(x, y,
/// paired = TRUE) (R 4.x): zero differences dropped; exact when n < 50 and
/// there are neither ties nor zeros; else the normal approximation with the
/// tie correction of the variance and a continuity correction. Statistic V.
TestResult wilcoxonSignedRank(const std::vector<double>& differences);

/// Paired t test (R's t.test(x, y, paired = TRUE)); statistic t, df = n − 1.
TestResult pairedTTest(const std::vector<double>& differences);

/// McNemar's test with continuity correction (R's mcnemar.test): b = reference
/// correct & condition wrong, c = the reverse. X² = (|b − c| − 1)² / (b + c), df 1.
TestResult mcnemarTest(int b, int c);

/// Exact two-sided binomial test of x successes in n at p (R's binom.test,
/// relative tolerance 1 + 1e-7 in the two-sided sum).
TestResult binomialTest(int x, int n, double p = 0.5);

/// Holm (1979) adjustment (R's p.adjust(method = "holm")); missing p stay missing.
std::vector<std::optional<double>> holmAdjust(const std::vector<std::optional<double>>& p);

struct PairedTestEntry {
  double snr_db = 0.0;
  std::string condition, reference, test;
  TestResult result;
  std::optional<double> p_holm;
  bool supplementary = false;  ///< true: trial-level test ignoring the clustering within subjects
  std::string note;
};

struct PairedTests {
  std::vector<PairedTestEntry> entries;
  std::vector<std::string> notes;  ///< skipped subjects/cells and why
};

/// Test names used in the entries.
inline constexpr const char* kWilcoxon = "wilcoxon_signed_rank";
inline constexpr const char* kTTestRau = "paired_t_rau";
inline constexpr const char* kMcNemar = "mcnemar";
inline constexpr const char* kSignTest = "binomial_sign";

/// All tests of every non-reference condition against the reference at every
/// SNR. Subject values: the count correct when every used subject has the same
/// number of trials in both cells, else the proportion; subjects lacking either
/// cell are left out (and noted). Trial pairs for McNemar and the sign test
/// match subject, SNR and item. Holm runs over each test's family (one test
/// type across all SNR × condition entries).
PairedTests runPairedTests(const Design& design);

}  // namespace fala::analysis
