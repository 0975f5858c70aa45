// Geometry of the voting window (Fig. 13): pure arithmetic, so the GUI test
// can click where the buttons are for a given window size.
#include <algorithm>
#include <cmath>

#include "fala/experiment/voting_window.h"

namespace fala::experiment {
namespace {
constexpr float kMargin = 16;       // px around and between the two halves
constexpr float kGap = 8;           // px between buttons
constexpr float kProgressH = 56;    // px: one text line and the bar
constexpr float kWideH = 48;        // px: "none of the above" and replay buttons
constexpr float kClipShare = 0.6f;  // the clip gets 60 % of the width, as in Fig. 13
}  // namespace

PanelLayout layoutPanel(int itemCount, int fbWidth, int fbHeight, int clipWidth, int clipHeight) {
  PanelLayout l;
  const float W = static_cast<float>(fbWidth), H = static_cast<float>(fbHeight);
  const float split = std::floor(W * kClipShare);
  l.clipArea = {kMargin, kMargin, split - 1.5f * kMargin, H - 2 * kMargin};
  const float aspect =
      clipWidth > 0 && clipHeight > 0 ? static_cast<float>(clipWidth) / clipHeight : 4.0f / 3.0f;
  float cw = l.clipArea.w, ch = cw / aspect;
  if (ch > l.clipArea.h) {
    ch = l.clipArea.h;
    cw = ch * aspect;
  }
  l.clip = {std::floor(l.clipArea.x + (l.clipArea.w - cw) / 2),
            std::floor(l.clipArea.y + (l.clipArea.h - ch) / 2), std::floor(cw), std::floor(ch)};

  l.panel = {split + kMargin / 2, kMargin, W - split - 1.5f * kMargin, H - 2 * kMargin};
  l.progress = {l.panel.x, l.panel.y, l.panel.w, kProgressH};
  const int n = std::max(itemCount, 0);
  l.columns = n > 12 ? 3 : (n > 4 ? 2 : 1);
  const int rows = (n + l.columns - 1) / l.columns;
  const float gridTop = l.progress.y + kProgressH + kMargin;
  const float gridBottom = l.panel.y + l.panel.h - 2 * (kWideH + kGap) - kMargin;
  const float bw = std::floor((l.panel.w - (l.columns - 1) * kGap) / l.columns);
  float bh = rows > 0 ? std::floor((gridBottom - gridTop - (rows - 1) * kGap) / rows) : 0;
  bh = std::clamp(bh, 20.0f, 64.0f);
  for (int i = 0; i < n; ++i) {
    const int r = i / l.columns, c = i % l.columns;
    l.items.push_back({l.panel.x + c * (bw + kGap), gridTop + r * (bh + kGap), bw, bh});
  }
  const float afterGrid = rows > 0 ? l.items.back().y + bh + kMargin : gridTop;
  l.none = {l.panel.x, afterGrid, l.panel.w, kWideH};
  l.replay = {l.panel.x, afterGrid + kWideH + kGap, l.panel.w, kWideH};
  return l;
}

std::string shortcutKey(int index) {
  if (index < 0) return "";
  if (index < 9) return std::string(1, static_cast<char>('1' + index));
  if (index < 35) return std::string(1, static_cast<char>('A' + index - 9));
  return "";
}

}  // namespace fala::experiment
