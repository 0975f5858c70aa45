// The README.md written into every report folder: its files and the keys of results.json.
#pragma once

#include <string>

namespace fala::analysis {

/// The README text (Markdown).
std::string reportReadme();

}  // namespace fala::analysis
