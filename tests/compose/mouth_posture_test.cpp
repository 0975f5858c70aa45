// Image measures of the default head's mouth at the viseme models' real
// targets (paper Fig. 12): the dark inner mouth at [a] against the [p]
// closure, the lip width at [u] against [i]. The mouth is located by
// projecting the head's landmarks through the clip camera.
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "fala/compose/face_view.h"
#include "fala/compose/talking_head.h"
#include "fala/render/image_measures.h"
#include "fala/visemes/viseme.h"

#include "compose_test_util.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;

// Vermilion: red clearly above green (the default head's lip colour is sRGB
// (182, 82, 84), its skin (222, 168, 142): R/G 2.2 against 1.3).
bool redDominant(const uint8_t* p) {
  return p[0] > 60 && p[0] > 1.6 * p[1] && p[0] > 1.4 * p[2];
}

/// Horizontal extent (pixels) of the vermilion in `r`: the widest row's span
/// from its leftmost to its rightmost red-dominant pixel.
int lipWidth_px(const render::Image& img, const render::PixelRect& r) {
  int widest = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    int left = -1, right = -1;
    for (int x = r.x; x < r.x + r.width; ++x) {
      if (!redDominant(img.pixel(x, y))) continue;
      if (left < 0) left = x;
      right = x;
    }
    if (left >= 0) widest = std::max(widest, right - left + 1);
  }
  return widest;
}

class DefaultHeadMouth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new compose::TalkingHead(compose::loadHead("default"), compose::FrameSize{640, 480});
  }
  static void TearDownTestSuite() {
    delete head_;
    head_ = nullptr;
  }

  render::Image at(const char* viseme) {
    const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
    render::Image img = head_->renderPosture(model.viseme(viseme).target);
    if (const char* dump = std::getenv("FALA_COMPOSE_DUMP")) {
      render::writePng(fs::path(dump) / (std::string("mouth-") + viseme + ".png"), img);
    }
    return img;
  }
  render::PixelRect mouth() const { return compose::mouthRegion(head_->camera(), 640, 480, landmarks()); }
  static const face::Landmarks& landmarks() { return head_->head().landmarks; }

  static compose::TalkingHead* head_;
};
compose::TalkingHead* DefaultHeadMouth::head_ = nullptr;

TEST_F(DefaultHeadMouth, InnerMouthShowsDarkAtTheATargetAndNotAtThePClosure) {
  const render::PixelRect r = mouth();
  ASSERT_GT(r.width, 40);
  ASSERT_GT(r.height, 20);
  const render::Image a = at("a"), p = at("p1"), rest = at("rest");
  const size_t darkA = render::darkPixelCount(a.rgba, a.width, a.height, r);
  const size_t darkP = render::darkPixelCount(p.rgba, p.width, p.height, r);
  const size_t darkRest = render::darkPixelCount(rest.rgba, rest.width, rest.height, r);
  RecordProperty("dark_px_a", static_cast<int>(darkA));
  RecordProperty("dark_px_p", static_cast<int>(darkP));
  // [a]: the jaw down 10 mm and the lips apart (cdv target, data/visemes/cdv.toml)
  // must show the inner mouth: at least 1.5 % of the mouth rectangle dark,
  // and at least 3 times what the [p] closure shows (lips together: ~nothing).
  EXPECT_GE(static_cast<double>(darkA), 0.015 * r.width * r.height) << "dark px at [a]: " << darkA;
  EXPECT_GE(darkA, 3 * darkP + 1) << "dark px at [a] " << darkA << ", at [p] " << darkP;
  std::printf("mouth rectangle %dx%d px: dark px rest %zu, [p1] %zu, [a] %zu\n", r.width, r.height, darkRest,
              darkP, darkA);
  // Regression (2026-12-12): the lips' voluntary components once subtracted the
  // corner's jaw share from every lip vertex, so beside the midline the slit
  // stayed open at a bilabial closure (118 dark px against 25 at rest). The
  // closure must look at least as closed as the mouth at rest, within 0.2 % of
  // the rectangle.
  EXPECT_LE(static_cast<double>(darkP), static_cast<double>(darkRest) + 0.002 * r.width * r.height)
      << "dark px at [p] " << darkP << ", at rest " << darkRest;
}

TEST_F(DefaultHeadMouth, MouthIsNarrowerAtUThanAtI) {
  const render::PixelRect r = mouth();
  const int u = lipWidth_px(at("u"), r), i = lipWidth_px(at("i1"), r), rest = lipWidth_px(at("rest"), r);
  RecordProperty("lip_width_px_u", u);
  RecordProperty("lip_width_px_i", i);
  // The corner targets: [u] P2x = -6 mm (rounded, protruded), [i1] +4 mm
  // (spread): 38 mm of mouth width against 58 mm (50 mm at rest). Projected at
  // this framing (~1.8 px/mm at 640x480), [u] must be clearly narrower: by at
  // least 15 % of [i] (the targets give 34 %).
  std::printf("vermilion width px: rest %d, [u] %d, [i1] %d\n", rest, u, i);
  EXPECT_GT(rest, 60) << "the vermilion was not found in the mouth rectangle";
  EXPECT_LT(u, 0.85 * i) << "lip width [u] " << u << " px, [i] " << i << " px";
  EXPECT_LT(u, rest);
  EXPECT_GT(i, rest);
}

}  // namespace
}  // namespace fala::test
