// The same inputs give byte-identical frames: two renderers in one process,
// and two `fala render` runs of the same utterance (decoded frame by frame).
#include <algorithm>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include "fala/compose/talking_head.h"
#include "fala/render/image_measures.h"
#include "fala/visemes/viseme.h"

#include "compose_test_util.h"
#include "ffmpeg_probe.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;

TEST(Determinism, TwoTalkingHeadsRenderTheSamePostureToTheSameBytes) {
  const visemes::Posture a = visemes::VisemeModel::builtin("cdv").viseme("a").target;
  std::vector<uint8_t> first;
  {
    compose::TalkingHead head(compose::loadHead("default"), {320, 240});
    first = head.renderPosture(a).rgba;
  }
  compose::TalkingHead head(compose::loadHead("default"), {320, 240});
  const std::vector<uint8_t> second = head.renderPosture(a).rgba;
  ASSERT_EQ(first.size(), second.size());
  EXPECT_EQ(render::differingPixelCount(first, second), 0u);
  // And a posture rendered after others is the same as rendered first.
  head.renderPosture(visemes::VisemeModel::builtin("cdv").viseme("u").target);
  EXPECT_EQ(render::differingPixelCount(first, head.renderPosture(a).rgba), 0u);
}

TEST(Determinism, TwoRendersOfTheDemoGiveIdenticalFrames) {
  const fs::path dir = scratchDir("determinism");
  const fs::path wav = sourceDir() / "data/demo/eu-falo-papa.wav";
  std::vector<ProbedClip> clips;
  for (const char* name : {"one.mkv", "two.mkv"}) {
    const RunResult r = runFala({"render", "--audio", wav.string(), "--phones", demoTextGrid().string(),
                                 "--size", "160x120", "-o", (dir / name).string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    clips.push_back(probeClip(dir / name, true));
  }
  ASSERT_EQ(clips[0].rgba.size(), 48u);
  ASSERT_EQ(clips[1].rgba.size(), 48u);
  size_t moving = 0;
  for (size_t k = 0; k < 48; ++k) {
    EXPECT_TRUE(clips[0].rgba[k] == clips[1].rgba[k]) << "frame " << k << " differs between two renders";
    if (k > 0) moving += render::differingPixelCount(clips[0].rgba[k], clips[0].rgba[k - 1]) > 0;
  }
  EXPECT_GT(moving, 20u) << "the face should move in most frames of the utterance";
  EXPECT_TRUE(clips[0].audioBytes == clips[1].audioBytes);
}

}  // namespace
}  // namespace fala::test

namespace fala::test {
namespace {

// Culling back faces (on for the default head, for speed) must hardly change
// what the camera sees: the default head's surfaces are closed and wound
// counter-clockwise outward.
TEST(DefaultHeadCulling, LeavesTheFramesUnchanged) {
  compose::TalkingHead head(compose::loadHead("default"), {320, 240});
  const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
  for (const char* v : {"rest", "a", "u", "i1", "p1"}) {
    head.setCullBackFaces(false);
    const render::Image full = head.renderPosture(model.viseme(v).target);
    head.setCullBackFaces(true);
    const render::Image culled = head.renderPosture(model.viseme(v).target);
    // Measured: nothing differs at rest; with the mouth open a few pixels at the
    // lip edges differ (an inner-lip strip seen edge-on from behind, 5-54 px at
    // 320x240). At most 0.1 % of the frame; the mouth tests pass either way.
    const size_t differing = render::differingPixelCount(full.rgba, culled.rgba);
    EXPECT_LE(differing, full.rgba.size() / 4 / 1000) << "viseme " << v;
    int minX = 9999, minY = 9999, maxX = -1, maxY = -1;
    for (int y = 0; y < full.height; ++y)
      for (int x = 0; x < full.width; ++x)
        if (std::memcmp(full.pixel(x, y), culled.pixel(x, y), 4) != 0)
          minX = std::min(minX, x), maxX = std::max(maxX, x), minY = std::min(minY, y),
          maxY = std::max(maxY, y);
    std::printf("culling, viseme %s: %zu px differ in x %d..%d, y %d..%d\n", v, differing, minX, maxX, minY,
                maxY);
  }
}

}  // namespace
}  // namespace fala::test
