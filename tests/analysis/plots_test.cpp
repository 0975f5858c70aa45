// The confusion heatmaps read back from their PNG: every cell at its row and column with its value's
// colour (the geometry and colour ramp come from the library, not copied here); condition styles.
#include "fala/analysis/plots.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "fala/analysis/confusions.h"

#include "support/test_support.h"

namespace fala::analysis {
namespace {
namespace fs = std::filesystem;

struct Png {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> pixels;
  std::array<int, 3> at(int x, int y) const {
    const size_t k = (static_cast<size_t>(y) * width + x) * channels;
    return {pixels[k], pixels[k + 1], pixels[k + 2]};
  }
};

Png readPng(const fs::path& path) {
  Png png;
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) {
    ADD_FAILURE() << "cannot open " << path << ": " << OIIO::geterror();
    return png;
  }
  const OIIO::ImageSpec& spec = in->spec();
  png.width = spec.width, png.height = spec.height, png.channels = spec.nchannels;
  png.pixels.resize(static_cast<size_t>(png.width) * png.height * png.channels);
  EXPECT_TRUE(in->read_image(0, 0, 0, png.channels, OIIO::TypeDesc::UINT8, png.pixels.data()));
  in->close();
  return png;
}

// An asymmetric matrix: row i has counts that differ from every other row and column, none of them
// uniform, and row 0 and the last column (the "none" column) carry values of their own.
ConfusionMatrix asymmetricMatrix(int rows, int cols, const std::string& condition) {
  ConfusionMatrix m;
  m.condition = condition;
  m.snr_db = -12;
  for (int i = 0; i < rows; ++i) m.stimuli.push_back("s" + std::to_string(i));
  for (int j = 0; j < cols; ++j) m.responses.push_back(j + 1 == cols ? "none" : "r" + std::to_string(j));
  m.counts.assign(static_cast<size_t>(rows), std::vector<int>(static_cast<size_t>(cols), 0));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      m.counts[static_cast<size_t>(i)][static_cast<size_t>(j)] = (7 * i + 3 * j * j + i * j) % 23;
  return m;
}

// Every cell's centre pixel has the colour of its row proportion (±2 per channel: PNG rounding only,
// the centre is far from any edge), and no two neighbouring cells swap.
void checkHeatmap(int rows, int cols) {
  const ConfusionMatrix m = asymmetricMatrix(rows, cols, "cond" + std::to_string(rows));
  const fs::path dir = fala::test::scratchDir("heatmap-" + std::to_string(rows) + "x" + std::to_string(cols));
  const PlotFile plot = writeHeatmap(m, dir);
  ASSERT_EQ(plot.files.size(), 2u);
  EXPECT_EQ(plot.files[0].extension(), ".png");
  EXPECT_EQ(plot.files[1].extension(), ".svg");
  const Png png = readPng(plot.files[0]);
  ASSERT_GE(png.channels, 3);
  ASSERT_EQ(png.width, heatmapLayout().width_px);
  ASSERT_EQ(png.height, heatmapLayout().height_px);
  int wrong = 0;
  std::set<std::array<int, 3>> colours;
  for (int i = 0; i < rows; ++i) {
    int total = 0;
    for (int v : m.counts[static_cast<size_t>(i)]) total += v;
    for (int j = 0; j < cols; ++j) {
      const double share =
          static_cast<double>(m.counts[static_cast<size_t>(i)][static_cast<size_t>(j)]) / total;
      const auto want = heatmapColour(share);
      const auto px = heatmapCellCentrePx(i, j, rows, cols);
      const auto got = png.at(px[0], px[1]);
      colours.insert(want);
      bool ok = true;
      for (int c = 0; c < 3; ++c) ok = ok && std::abs(got[c] - want[c]) <= 2;
      if (!ok && ++wrong <= 5)
        ADD_FAILURE() << rows << "x" << cols << " cell (" << i << ", " << j << ") at pixel (" << px[0] << ", "
                      << px[1] << "): got " << got[0] << "," << got[1] << "," << got[2] << ", want "
                      << want[0] << "," << want[1] << "," << want[2];
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(colours.size(), 5u);  // the matrix is not a flat colour: a misplaced cell shows
  // The cells reach the frame: 3 px inside each corner of the grid is that corner cell's colour.
  const HeatmapLayout& l = heatmapLayout();
  const int x0 = static_cast<int>(std::ceil(l.left * l.width_px)) + 3;
  const int x1 = static_cast<int>(std::floor(l.right * l.width_px)) - 3;
  const int y0 = static_cast<int>(std::ceil((1 - l.top) * l.height_px)) + 3;
  const int y1 = static_cast<int>(std::floor((1 - l.bottom) * l.height_px)) - 3;
  const std::array<std::array<int, 4>, 4> corners = {
      {{x0, y0, 0, 0}, {x1, y0, 0, cols - 1}, {x0, y1, rows - 1, 0}, {x1, y1, rows - 1, cols - 1}}};
  for (const auto& [x, y, i, j] : corners) {
    int total = 0;
    for (int v : m.counts[static_cast<size_t>(i)]) total += v;
    const auto want =
        heatmapColour(static_cast<double>(m.counts[static_cast<size_t>(i)][static_cast<size_t>(j)]) / total);
    const auto got = png.at(x, y);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 2) << "corner cell (" << i << ", " << j << ")";
  }
}

TEST(AnalysisPlots, HeatmapOf27x28DrawsEveryCellAtItsRowAndColumn) {
  checkHeatmap(27, 28);
}

TEST(AnalysisPlots, HeatmapOf2x3DrawsEveryCellAtItsRowAndColumn) {
  checkHeatmap(2, 3);
}

TEST(AnalysisPlots, HeatmapColourRampIsLinearFromWhite) {
  EXPECT_EQ(heatmapColour(0), (std::array<int, 3>{255, 255, 255}));
  const auto full = heatmapColour(1), half = heatmapColour(0.5);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(full[c], 160);
    EXPECT_NEAR(half[c], (255 + full[c]) / 2.0, 1.0);
  }
}

TEST(AnalysisPlots, EveryConditionHasItsOwnColourMarkerAndLineStyle) {
  std::set<std::array<int, 3>> colours;
  std::set<std::string> markers;
  std::set<int> lines;
  for (size_t k = 0; k < 8; ++k) {
    const ConditionStyle s = conditionStyle(k);
    colours.insert(s.rgb), markers.insert(s.marker), lines.insert(s.line_style);
  }
  EXPECT_EQ(colours.size(), 8u);
  EXPECT_EQ(markers.size(), 8u);
  EXPECT_EQ(lines.size(), 8u);
  EXPECT_EQ(conditionStyle(0).rgb, (std::array<int, 3>{0, 0, 0}));  // the reference: black
}

}  // namespace
}  // namespace fala::analysis
