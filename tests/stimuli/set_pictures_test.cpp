// The pictures of a set encoded once: the talking head with its held frames
// reused is the head rendered frame by frame; the still is the still; shards
// cover every unit exactly once.
#include "fala/stimuli/set_pictures.h"

#include <set>

#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/media/clip_reader.h"
#include "fala/motion/trajectory.h"
#include "fala/stimuli/audio_set.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/shards.h"
#include "fala/stimuli/talking_head_frames.h"

#include "support/test_support.h"

namespace fala::stimuli {
namespace {
namespace fs = std::filesystem;

std::vector<std::vector<uint8_t>> decoded(const fs::path& clip) {
  media::ClipReader reader(clip);
  std::vector<std::vector<uint8_t>> frames;
  for (media::VideoFrame f; reader.nextFrame(f);) frames.push_back(f.rgba);
  return frames;
}

// Alpha is not stored in the clips (it decodes as 255): compare RGB.
bool sameRgb(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  if (a.size() != b.size()) return false;
  for (size_t n = 0; n < a.size(); ++n)
    if (n % 4 != 3 && a[n] != b[n]) return false;
  return true;
}

TEST(TalkingHeadVideo, DecodesToTheFramesRenderedOneByOne) {
  const Protocol p = loadProtocol(test::fixture("protocols/minimal.toml"));
  const fs::path dir = test::scratchDir("th-video");
  const std::vector<CleanSpeech> speech = prepareSpeech(p, dir / "speech");
  const double lead_s = 0.3;
  const phonetics::Transcription t = shiftedTranscription(speech[0].transcription, lead_s);
  const media::VideoFormat format{160, 120, {25, 1}};
  const int64_t count = media::framesCovering(t.end_s() + 0.3, format.fps);
  const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
  compose::TalkingHead head(compose::loadHead("default"), {160, 120});
  head.setCullBackFaces(true);
  StageTimes times;
  const media::EncodedVideo video = renderTalkingHeadVideo(head, t, model, format, count, {}, &times);
  ASSERT_EQ(video.frames(), count);
  EXPECT_GT(times[Stage::Rendering], 0);
  EXPECT_GT(times[Stage::Encoding], 0);
  media::ClipWriter(dir / "th.mkv", video, media::AudioBuffer{}).finish();
  const auto frames = decoded(dir / "th.mkv");
  ASSERT_EQ(static_cast<int64_t>(frames.size()), count);

  const auto trajectory = motion::FiducialTrajectory::build(visemes::assignVisemes(t, model));
  size_t held = 0, moving = 0;
  for (int64_t k = 0; k < count; ++k) {
    const visemes::Posture posture = trajectory.at(format.fps.frameTime_s(k));
    if (k > 0) {
      const bool same = posture.flat() == trajectory.at(format.fps.frameTime_s(k - 1)).flat();
      held += same;
      moving += !same;
    }
    ASSERT_TRUE(sameRgb(frames[static_cast<size_t>(k)], head.renderPosture(posture).rgba))
        << "frame " << k << " is not the posture rendered on its own";
  }
  // The lead-in and lead-out hold the rest posture: frames were reused, and the head moves.
  EXPECT_GE(held, 10u);
  EXPECT_GE(moving, 10u);
}

TEST(StillVideo, EveryFrameIsTheStill) {
  const fs::path dir = test::scratchDir("still-video");
  const media::VideoFormat format{64, 48, {30, 1}};
  const render::Image still = stillFrame(StillFrame::Blank, format);
  media::ClipWriter(dir / "still.mkv", stillVideo(still, format, 17), media::AudioBuffer{}).finish();
  const auto frames = decoded(dir / "still.mkv");
  ASSERT_EQ(frames.size(), 17u);
  for (const auto& f : frames) ASSERT_EQ(f, still.rgba);
}

// The still is stored once (ZMBV: one key frame, empty deltas): every frame
// decodes to the still exactly, at a small part of the size of FFV1 packets
// repeated for every frame (what audio-only clips were before).
TEST(StillVideo, NeutralFaceStoredOnceLosslessly) {
  const fs::path dir = test::scratchDir("still-once");
  const media::VideoFormat format{320, 240, {30, 1}};
  const render::Image still = stillFrame(StillFrame::NeutralFace, format);
  const int64_t count = 90;
  const media::EncodedVideo once = stillVideo(still, format, count);
  media::VideoEncoder ffv1(format);
  ffv1.writeFrame(still.rgba);
  for (int64_t k = 1; k < count; ++k) ffv1.repeatFrame();
  const media::EncodedVideo repeated = ffv1.finish();
  EXPECT_LT(once.bytes(), repeated.bytes() / 10) << once.bytes() << " vs " << repeated.bytes() << " bytes";
  media::ClipWriter(dir / "still.mkv", once, media::AudioBuffer{}).finish();
  media::ClipReader reader(dir / "still.mkv");
  EXPECT_EQ(reader.info().frameCount, count);
  int64_t k = 0;
  for (media::VideoFrame f; reader.nextFrame(f); ++k) {
    ASSERT_EQ(f.pts_s, format.fps.frameTime_s(k));
    ASSERT_TRUE(sameRgb(f.rgba, still.rgba)) << "frame " << k;
  }
  EXPECT_EQ(k, count);
}

TEST(Shards, EveryUnitInExactlyOneShardInProtocolOrder) {
  const Protocol p = loadProtocol(test::fixture("protocols/minimal.toml"));
  const std::vector<WorkUnit> every = allUnits(p);
  ASSERT_FALSE(every.empty());
  for (int n : {1, 2, 3, 7}) {
    std::multiset<std::pair<size_t, long>> seen;
    for (int k = 1; k <= n; ++k) {
      const std::vector<WorkUnit> units =
          shardUnits(p, parseShard(std::to_string(k) + "/" + std::to_string(n)));
      for (size_t u = 0; u < units.size(); ++u) {
        const WorkUnit& expected = every[static_cast<size_t>(k - 1) + u * static_cast<size_t>(n)];
        EXPECT_EQ(units[u].item, expected.item);
        EXPECT_EQ(units[u].condition, expected.condition);
        seen.insert({units[u].item, units[u].condition ? static_cast<long>(*units[u].condition) : -1});
      }
    }
    EXPECT_EQ(seen.size(), every.size()) << n << " shards";
    for (const WorkUnit& u : every)
      EXPECT_EQ(seen.count({u.item, u.condition ? static_cast<long>(*u.condition) : -1}), 1u);
  }
  for (const char* bad : {"0/2", "3/2", "1/0", "1-2", "1/2x", ""})
    EXPECT_THROW(parseShard(bad), InputError) << bad;
}

}  // namespace
}  // namespace fala::stimuli
