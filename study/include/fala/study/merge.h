// Several stations' study databases as one (docs/database.md, "Several
// stations"): the same study (protocol and manifest hashes) required, subject
// codes unique across the inputs, every row of every input copied exactly
// once with its ids shifted past the rows copied before it. `fala session
// merge` writes the result to a file; `fala analyze` merges in memory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fala/study/sqlite.h"

namespace fala::study {

/// What one input held (rows copied from it).
struct MergedInput {
  std::string path;
  int schemaVersion = 0;
  int64_t subjects = 0;
  int64_t responses = 0;  ///< every responses row, withdrawn (undone) ones included
  int64_t liveResponses = 0;
};

struct MergeSummary {
  std::vector<MergedInput> inputs;
  int64_t subjects = 0, responses = 0, liveResponses = 0;
};

/// Checks every input (a readable, undamaged fala study database of a schema
/// version this fala reads, holding a study row) and that together they can
/// be merged; throws InputError naming the file (and, for two inputs that
/// disagree, both files and what differs: study id, protocol or manifest
/// hash; the subject code found in two inputs; the same file given twice).
/// Then copies them, in the order given, into `into`, an empty database on
/// which the current schema is created (its meta row `merged_from` lists the
/// inputs). Live-session owners (session_owners) are not copied: a merged
/// database has no live session.
MergeSummary mergeStudyDatabases(const std::vector<std::filesystem::path>& inputs, const Connection& into);

/// The same into a new file `output`, written under a temporary name in its
/// folder and renamed when complete (nothing half-written on failure). An
/// existing `output` is refused unless `force`; an output that is one of the
/// inputs always is.
MergeSummary mergeStudyDatabasesToFile(const std::vector<std::filesystem::path>& inputs,
                                       const std::filesystem::path& output, bool force);

}  // namespace fala::study
