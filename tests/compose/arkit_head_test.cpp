// An ARKit-rigged head rendered (docs/arkit.md): facecap (../shared/heads,
// "model by Face Cap"; skipped when absent) picks the ArkitRig by itself, and
// at the cdv targets its jaw is open at [a] and its lips closed at [p], as the
// default head's pixel tests require (mouth_posture_test.cpp).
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

// Rows, in the mouth rectangle's midline column band (±3 px), whose pixels
// are all "inner mouth": darker than the lit lips by `drop` of luma. The
// facecap mesh is untextured (uniform grey-white): the lips are lit, the gap
// between them shows the cavity and the teeth in shadow.
int gapRows(const render::Image& img, const render::PixelRect& r, const render::Image& rest, double drop) {
  const int cx = r.x + r.width / 2;
  int rows = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    bool dark = true;
    for (int x = cx - 3; x <= cx + 3 && dark; ++x) {
      auto luma = [&](const render::Image& im) {
        const uint8_t* p = im.pixel(x, y);
        return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      };
      dark = luma(img) < luma(rest) - drop;
    }
    rows += dark;
  }
  return rows;
}

TEST(ArkitHead, FacecapOpensItsJawAtAAndClosesItsLipsAtP) {
  const auto shared = sharedDir();
  if (!shared || !fs::exists(*shared / "heads/facecap.glb"))
    GTEST_SKIP() << "../shared/heads/facecap.glb absent";
  compose::TalkingHead head(
      compose::loadHead((*shared / "heads/facecap.glb").string(), fixture("heads/facecap.landmarks.json")),
      compose::FrameSize{640, 480});
  ASSERT_TRUE(head.animator().isArkit());
  const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
  auto at = [&](const char* viseme) {
    head.animator().reset();  // each posture solved from rest, as a first frame
    render::Image img = head.renderPosture(model.viseme(viseme).target);
    if (const char* dump = std::getenv("FALA_COMPOSE_DUMP"))
      render::writePng(fs::path(dump) / (std::string("facecap-") + viseme + ".png"), img);
    return img;
  };
  const render::Image rest = at("rest"), a = at("a"), p = at("p1");
  const render::PixelRect r = compose::mouthRegion(head.camera(), 640, 480, head.head().landmarks);
  const uint8_t* bg = head.renderer().renderer().lighting().background;
  const auto restBox = render::foregroundBounds(rest.rgba, rest.width, rest.height, bg);
  const auto openBox = render::foregroundBounds(a.rgba, a.width, a.height, bg);
  const auto closedBox = render::foregroundBounds(p.rgba, p.width, p.height, bg);
  ASSERT_TRUE(restBox && openBox && closedBox);
  const int chinDropA = openBox->y + openBox->height - (restBox->y + restBox->height);
  const int gapA = gapRows(a, r, rest, 25.0), gapP = gapRows(p, r, rest, 25.0);
  std::printf("facecap: mouth rectangle %dx%d px; chin drop [a] %d px; gap rows [a] %d, [p1] %d\n", r.width,
              r.height, chinDropA, gapA, gapP);
  RecordProperty("gap_rows_a", gapA);
  RecordProperty("gap_rows_p", gapP);
  // [a] (cdv: jaw 10 mm down): at ~1.6 px/mm the chin drops by at least 8 px
  // and a band of at least 5 rows between the lips turns dark.
  EXPECT_GE(chinDropA, 8);
  EXPECT_GE(gapA, 5);
  // [p]: the lips together: at most the 2–3 rows of the shading line where
  // the compressed lips meet (measured 2 on 2026-12-16; 13 at [a]).
  EXPECT_LE(gapP, 3);
  const face::ArkitSolve& s = head.animator().lastSolve();
  EXPECT_LT(s.rms_mm, 1.5) << "the [p] closure reproduced on the fiducials";
}

}  // namespace
}  // namespace fala::test
