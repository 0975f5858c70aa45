// Trials indexed for the statistics: factor levels and per-trial level indices.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fala/analysis/trials.h"

namespace fala::analysis {

/// Counts of one cell.
struct Count {
  int correct = 0;
  int n = 0;
  double proportion() const { return n ? static_cast<double>(correct) / n : 0.0; }
};

/// Levels and per-trial indices. Conditions are ordered as R orders a factor
/// releveled to the reference: the reference first, the others in byte
/// (C-locale) order; SNRs ascending; subjects and items in byte order.
struct Design {
  std::vector<std::string> subjects, conditions, items;
  std::vector<double> snrs_db;
  std::vector<int> subject, condition, snr, item;  ///< per trial
  std::vector<uint8_t> correct;                    ///< per trial, 0/1
  std::vector<std::string> response;               ///< per trial (may be empty)
  int reference = 0;                               ///< index of the reference condition (always 0)

  size_t trials() const { return correct.size(); }
  int cellIndex(int cond, int snrIndex) const { return cond * static_cast<int>(snrs_db.size()) + snrIndex; }
  int cells() const { return static_cast<int>(conditions.size() * snrs_db.size()); }

  /// counts[subject][cell]
  std::vector<std::vector<Count>> subjectCellCounts() const;
  /// counts[cell] over all subjects
  std::vector<Count> cellCounts() const;
};

/// Builds the design; `reference` must be one of the trials' conditions when not
/// empty (else the first condition in byte order is the reference). Throws
/// InputError when there are no trials or the reference is absent.
Design buildDesign(const TrialSet& set, const std::string& reference);

}  // namespace fala::analysis
