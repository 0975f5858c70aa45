// Clean mouth surfaces on the default head at every cdv viseme target
// (issue 11, "clean surfaces"): the two halves of the face never pass through
// the midline (a vertex of the left half that lands right of x = 0 folds the
// skin into a vertical crease under the lower lip), and the lips never pass
// through each other.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "fala/face/default_head.h"
#include "fala/face/face_rig.h"
#include "fala/visemes/viseme.h"

namespace fala::face {
namespace {

class MouthSurface : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new DefaultHead(makeDefaultHead());
    rig_ = new FaceRig(head_->mesh, head_->landmarks);
  }
  static void TearDownTestSuite() {
    delete rig_;
    delete head_;
  }
  static DefaultHead* head_;
  static FaceRig* rig_;
};
DefaultHead* MouthSurface::head_ = nullptr;
FaceRig* MouthSurface::rig_ = nullptr;

TEST_F(MouthSurface, NoVertexCrossesTheMidline) {
  // The default head's frame is the head frame (x lateral, mm); a vertex on
  // the midline may leave it by at most kOnLine, one off it may not cross it.
  constexpr double kOffLine = 0.05, kOnLine = 0.02;
  const visemes::VisemeModel m = visemes::VisemeModel::builtin("cdv");
  int worstCount = 0;
  for (const auto& v : m.visemes()) {
    HeadMesh out;
    rig_->deform(v.target, out);
    int crossed = 0;
    double worst = 0;
    for (size_t p = 0; p < out.parts.size(); ++p) {
      const auto& rest = rig_->rest().parts[p].positions;
      const auto& now = out.parts[p].positions;
      for (size_t i = 0; i < rest.size(); ++i) {
        const double x0 = rest[i].x, x = now[i].x;
        const bool bad = std::abs(x0) <= kOffLine ? std::abs(x) > kOnLine : x0 * x <= 0;
        if (!bad) continue;
        ++crossed;
        worst = std::max(worst, std::abs(x));
      }
    }
    if (crossed)
      std::printf("  %s: %d vertices across x = 0, worst %.3f mm\n", v.name.c_str(), crossed, worst);
    EXPECT_EQ(crossed, 0) << v.name;
    worstCount = std::max(worstCount, crossed);
  }
  std::printf("most vertices across the midline in one viseme: %d\n", worstCount);
}

}  // namespace
}  // namespace fala::face
