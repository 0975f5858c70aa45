// The one frame loop (TalkingHead::renderFrames) as `fala render` uses it: a
// clip whose held postures were not rendered nor encoded again decodes, frame
// by frame, to each posture rendered on its own; and MSAA changes pixels
// at edges (beyond the resolve's rounding).
#include <algorithm>
#include <array>
#include <cstdlib>

#include <gtest/gtest.h>

#include "fala/compose/talking_head.h"
#include "fala/media/clip_reader.h"
#include "fala/render/image_measures.h"

#include "compose_test_util.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;

// Alpha is not stored in the clips (it decodes as 255): compare RGB.
bool sameRgb(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  if (a.size() != b.size()) return false;
  for (size_t n = 0; n < a.size(); ++n)
    if (n % 4 != 3 && a[n] != b[n]) return false;
  return true;
}

TEST(FrameReuse, RenderedClipWithRepeatedFramesIsEveryPostureRenderedOnItsOwn) {
  const fs::path dir = scratchDir("frame-reuse");
  // 0.5 s of rest after the utterance: held frames at the end (and a rest at the start).
  const phonetics::Transcription t = demoTranscription();
  const media::AudioBuffer audio = testAudio(media::SampleEncoding::Pcm16, 16000, 1, t.end_s() + 0.5);
  const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
  compose::TalkingHead head(compose::loadHead("default"), {96, 72});
  compose::ClipOptions options;
  options.fps = {25, 1};
  head.renderClip(audio, "test audio", t, model, dir / "clip.mkv", options);
  const compose::FrameCounts counts = head.lastCounts();
  media::ClipReader reader(dir / "clip.mkv");
  std::vector<std::vector<uint8_t>> frames;
  for (media::VideoFrame f; reader.nextFrame(f);) frames.push_back(f.rgba);
  ASSERT_EQ(static_cast<int64_t>(frames.size()), media::framesCovering(audio, options.fps));
  EXPECT_EQ(counts.rendered + counts.reused, static_cast<int64_t>(frames.size()));
  EXPECT_GE(counts.reused, 10);  // the trailing half second at least
  EXPECT_GE(counts.rendered, 10);

  const motion::FiducialTrajectory trajectory = compose::speechTrajectory(t, model, options.trajectory);
  int64_t held = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const visemes::Posture posture = trajectory.at(options.fps.frameTime_s(static_cast<int64_t>(k)));
    if (k > 0) {  // held: lips, jaw and tongue all unchanged (the tongue may move while the lips hold)
      const visemes::Posture before = trajectory.at(options.fps.frameTime_s(static_cast<int64_t>(k) - 1));
      held += posture.flat() == before.flat() && posture.tongue == before.tongue;
    }
    ASSERT_TRUE(sameRgb(frames[k], head.renderPosture(posture).rgba))
        << "frame " << k << " is not its posture rendered on its own";
  }
  EXPECT_EQ(held, counts.reused);  // exactly the held postures were reused
}

// Incremental redraw (render::HeadRenderer::setIncremental, on in the
// offscreen renderer): frames drawn one after the other, each redrawing only
// the region that changed, are bit-identical to the same postures drawn in
// full, with and without MSAA; and most frames redraw much less than the frame.
class IncrementalRedraw : public ::testing::TestWithParam<int> {};

TEST_P(IncrementalRedraw, FramesEqualFullRedrawsOfTheSamePostures) {
  const int samples = GetParam();
  const phonetics::Transcription t = demoTranscription();
  const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
  const motion::FiducialTrajectory trajectory = compose::speechTrajectory(t, model);
  compose::TalkingHead head(compose::loadHead("default"), {160, 120}, {}, samples);
  render::HeadRenderer& renderer = head.renderer().renderer();
  const int64_t frames = media::framesCovering(t.end_s(), {30, 1});
  std::vector<render::Image> incremental;
  int64_t partial = 0, redrawn = 0;
  for (int64_t k = 0; k < frames; ++k) {
    incremental.push_back(head.renderPosture(trajectory.at(k / 30.0)));
    redrawn += renderer.lastRedrawnPixels();
    partial += renderer.lastRedrawnPixels() < 160 * 120;
  }
  renderer.setIncremental(false);
  for (int64_t k = 0; k < frames; ++k) {
    const render::Image full = head.renderPosture(trajectory.at(k / 30.0));
    ASSERT_EQ(full.rgba, incremental[static_cast<size_t>(k)].rgba)
        << "frame " << k << ": "
        << render::differingPixelCount(full.rgba, incremental[static_cast<size_t>(k)].rgba)
        << " pixels differ from the full redraw (samples " << samples << ")";
    ASSERT_EQ(renderer.lastRedrawnPixels(), 160 * 120);
  }
  EXPECT_GE(partial, frames - 2) << "all but the first frames redraw a region";
  EXPECT_LT(static_cast<double>(redrawn) / (frames * 160.0 * 120.0), 0.6)
      << "the region is most of the frame";
}

INSTANTIATE_TEST_SUITE_P(Samples, IncrementalRedraw, ::testing::Values(1, 4),
                         [](const auto& p) { return "samples" + std::to_string(p.param); });

TEST(FrameReuse, MsaaChangesPixelsAtEdges) {
  const visemes::Posture a = visemes::VisemeModel::builtin("cdv").viseme("a").target;
  compose::TalkingHead plain(compose::loadHead("default"), {160, 120});
  const render::Image one = plain.renderPosture(a);
  compose::TalkingHead smooth(compose::loadHead("default"), {160, 120}, {}, 4);
  ASSERT_GT(smooth.renderer().renderer().partCount(), 0u);
  const render::Image four = smooth.renderPosture(a);
  ASSERT_EQ(one.rgba.size(), four.rgba.size());
  // A pixel that differs must lie where the 1-sample image has an edge: a
  // neighbour that differs from it by more than 24 in some channel.
  const int w = one.width, h = one.height;
  auto at = [&](const render::Image& im, int x, int y, int c) {
    return static_cast<int>(im.rgba[(static_cast<size_t>(y) * w + x) * 4 + c]);
  };
  size_t differing = 0, offEdge = 0;
  std::array<size_t, 10> offEdgeByDiff{};
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1; x < w - 1; ++x) {
      int diff = 0;
      for (int c = 0; c < 3; ++c) diff = std::max(diff, std::abs(at(one, x, y, c) - at(four, x, y, c)));
      if (diff == 0) continue;
      ++differing;
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          for (int c = 0; c < 3; ++c) edge |= std::abs(at(one, x + dx, y + dy, c) - at(one, x, y, c)) > 24;
      offEdge += !edge;
      if (!edge) ++offEdgeByDiff[std::min(diff, 9)];
    }
  EXPECT_GT(differing, 100u) << "MSAA 4x left the silhouette unchanged";
  // Shading inside triangles is sampled once per pixel with MSAA too, so away
  // from edges the images agree to the rounding of the resolve (measured on
  // llvmpipe: 2471 pixels differ, 900 off edges, 739 of these by 1 level, 66
  // by more than 2). Allowed: off-edge differences above 2 levels (sub-pixel
  // features that are edges at 4 samples only) for at most 5 % of the differing pixels.
  size_t offEdgeLarge = 0;
  for (int d = 3; d < 10; ++d) offEdgeLarge += offEdgeByDiff[d];
  EXPECT_GT(differing - offEdge, differing / 2) << "most differences are at edges";
  EXPECT_LE(offEdgeLarge, differing / 20) << differing << " pixels differ, " << offEdge << " away from edges";
}

}  // namespace
}  // namespace fala::test
