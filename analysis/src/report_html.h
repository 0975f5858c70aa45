// Internal: the HTML report of an analysis.
#pragma once

#include <string>
#include <vector>

#include "fala/analysis/plots.h"
#include "fala/analysis/report.h"

namespace fala::analysis {

std::string reportHtml(const Analysis& analysis, const std::vector<PlotFile>& plots);

}  // namespace fala::analysis
