// Plots of the report drawn with PLplot's cairo drivers (pngcairo, svgcairo):
// the paper's Fig. 14 (% correct against SNR per condition), gains, psychometric
// curves and confusion heatmaps.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fala::analysis {

struct Analysis;
struct ConfusionMatrix;

/// A written plot: its base name and the files made ("fig14.png", "fig14.svg").
struct PlotFile {
  std::string name, title;
  std::vector<std::filesystem::path> files;
};

/// Draws every plot of the analysis into dir (PNG + SVG).
/// Each file is written to a temporary name and renamed when complete.
std::vector<PlotFile> writePlots(const Analysis& analysis, const std::filesystem::path& dir);

/// How a condition is drawn in every plot: one colour, one marker and one line style, by its
/// position in the design's condition order (the reference first), so that the same condition looks
/// the same in every figure and curves stay apart in a greyscale print.
struct ConditionStyle {
  std::array<int, 3> rgb;  ///< sRGB 0–255 (Okabe & Ito 2008 palette; the reference black)
  std::string marker;      ///< a UTF-8 glyph ("●", "▲", …)
  int line_style = 1;      ///< PLplot line style 1–8 (1 solid)
};
ConditionStyle conditionStyle(size_t conditionIndex);

/// The page layout of a confusion heatmap. Cell (row i, column j) of an R × C matrix (row 0 the first
/// presented item, at the top; column 0 the first response, at the left) covers, in page fractions
/// measured from the left and from the bottom edge,
///   x ∈ left + (right − left)·[j, j + 1]/C,  y ∈ bottom + (top − bottom)·[R − 1 − i, R − i]/R.
struct HeatmapLayout {
  int width_px = 760, height_px = 720;
  double left = 0.14, right = 0.95, bottom = 0.14, top = 0.92;
};
const HeatmapLayout& heatmapLayout();

/// The fill colour (sRGB 0–255) of a row proportion in [0, 1]: linear from white (0) to dark blue (1).
std::array<int, 3> heatmapColour(double proportion);

/// The PNG pixel (column, row from the top) at the centre of cell (i, j) of a rows × columns heatmap.
std::array<int, 2> heatmapCellCentrePx(int i, int j, int rows, int columns);

/// Draws one row-normalised heatmap (PNG + SVG) into dir, named confusion_<condition>_<snr>dB.
PlotFile writeHeatmap(const ConfusionMatrix& matrix, const std::filesystem::path& dir);

}  // namespace fala::analysis
