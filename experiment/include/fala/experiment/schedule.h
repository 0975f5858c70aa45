// Per-subject trial order: a seeded, constrained permutation of every stimulus
// (issue 5, "Schedule").
//
// Constraints: the same item never twice in a row; runs of one condition at
// most maxRunCondition long and of one SNR at most maxRunSnr long (0 = no
// cap); optionally, blocks by condition, whose order across subjects follows a
// balanced Latin square (Williams 1949). The same seed always gives the same
// schedule on every platform (the generator and shuffles are our own code).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fala/experiment/stimulus.h"

namespace fala::experiment {

struct ScheduleOptions {
  int maxRunCondition = 3;  ///< ≤ this many consecutive trials of one condition (ignored inside blocks)
  int maxRunSnr = 3;        ///< ≤ this many consecutive trials of one SNR
  bool blockByCondition = false;
  bool latinSquare = true;  ///< with blocks: block order from a Williams square row chosen by subjectOrdinal
};

struct ScheduledTrial {
  int index = 0;  ///< 0-based position
  int block = 0;  ///< 0 when not blocked
  Stimulus stimulus;
};

struct Schedule {
  uint64_t seed = 0;
  std::vector<std::string> blockOrder;  ///< condition ids in block order (empty when not blocked)
  std::vector<ScheduledTrial> trials;
};

/// Builds the schedule. Throws fala::Error when the constraints cannot be met
/// for these stimuli (e.g. one item making up more than half of a block).
Schedule makeSchedule(const std::vector<Stimulus>& stimuli, const ScheduleOptions& options, uint64_t seed,
                      int subjectOrdinal);

/// A seed for a subject derived from the study seed and the subject's code.
uint64_t subjectSeed(uint64_t studySeed, const std::string& subjectCode);

/// Row `row` of a balanced Latin square (Williams design) over n conditions:
/// each condition once per row, and each ordered pair of neighbours equally
/// often across the n rows (n even) or 2n rows (n odd).
std::vector<int> williamsRow(int n, int row);

/// Checks a schedule against the constraints; empty when it meets them, else
/// the first violation in words.
std::string checkSchedule(const Schedule& schedule, const ScheduleOptions& options);

}  // namespace fala::experiment
