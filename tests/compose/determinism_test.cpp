// The same inputs give byte-identical frames: two renderers in one process,
// and two `fala render` runs of the same utterance (decoded frame by frame).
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
