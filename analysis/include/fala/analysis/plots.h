// Plots of the report drawn with PLplot's cairo drivers (pngcairo, svgcairo):
// the paper's Fig. 14 (% correct against SNR per condition), gains, psychometric
// curves and confusion heatmaps.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fala::analysis {

struct Analysis;

/// A written plot: its base name and the files made ("fig14.png", "fig14.svg").
struct PlotFile {
  std::string name, title;
  std::vector<std::filesystem::path> files;
};

/// Draws every plot of the analysis into dir (PNG + SVG; heatmaps PNG only).
/// Each file is written to a temporary name and renamed when complete.
std::vector<PlotFile> writePlots(const Analysis& analysis, const std::filesystem::path& dir);

}  // namespace fala::analysis
