// [face] of a protocol (docs/face-life.md): the keys, their errors, the
// shipped protocols' choices, and one face-life schedule per item whatever
// the condition or SNR.
#include <gtest/gtest.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/motion/face_life.h"
#include "fala/stimuli/protocol.h"

#include "support/test_support.h"

namespace fala::stimuli {
namespace {

Protocol withFace(const std::string& face) {
  const std::string text = readFile(test::fixture("protocols/minimal.toml")) + "\n[face]\n" + face + "\n";
  const auto path = test::scratchDir("face_settings") / "p.toml";
  test::writeText(path, text);
  return loadProtocol(path);
}

TEST(FaceSettings, KeysAreReadAndDefaultToOff) {
  const Protocol none = loadProtocol(test::fixture("protocols/minimal.toml"));
  EXPECT_FALSE(none.face.blinks || none.face.gaze || none.face.headMotion);
  EXPECT_EQ(none.face.camera, "full");
  const Protocol p =
      withFace("blinks = true\nhead_motion = true\nblink_rate_per_min = 17\ncamera = \"lower\"");
  EXPECT_TRUE(p.face.blinks);
  EXPECT_FALSE(p.face.gaze);
  EXPECT_TRUE(p.face.headMotion);
  EXPECT_EQ(p.face.blinkRate_per_min, 17);
  EXPECT_EQ(p.face.camera, "lower");
}

TEST(FaceSettings, BadValuesNameTheKey) {
  for (const char* bad : {"camera = \"side\"", "blink_rate_per_min = 0", "blinks = 1", "wink = true"}) {
    try {
      withFace(bad);
      ADD_FAILURE() << "expected an InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("face."), std::string::npos) << e.what();
    }
  }
}

TEST(FaceSettings, ShippedProtocolsOffForThePaperOnForTheDemo) {
  const Protocol paper = loadProtocol(test::sourceDir() / "protocols/demartino-violaro.toml");
  EXPECT_FALSE(paper.face.blinks || paper.face.gaze || paper.face.headMotion);
  const Protocol demo = loadProtocol(test::sourceDir() / "protocols/demo.toml");
  EXPECT_TRUE(demo.face.blinks && demo.face.gaze && demo.face.headMotion);
}

TEST(FaceSettings, OneScheduleForEveryConditionAndSnrOfAnItem) {
  const Protocol demo = loadProtocol(test::sourceDir() / "protocols/demo.toml");
  ASSERT_GE(demo.items.size(), 2u);
  // The options (hence the schedule) are a function of the item alone: the
  // same for each of its conditions and SNRs, different between items.
  const motion::FaceLifeOptions a = faceLifeOptions(demo, 0), again = faceLifeOptions(demo, 0);
  const motion::FaceLifeOptions b = faceLifeOptions(demo, 1);
  EXPECT_EQ(a.seed, again.seed);
  EXPECT_NE(a.seed, b.seed);
  const auto sa = motion::FaceLifeSchedule::build(a, 3.0), sb = motion::FaceLifeSchedule::build(b, 3.0);
  ASSERT_FALSE(sa.blinks().empty());
  EXPECT_NE(sa.blinks().front().start_s, sb.blinks().front().start_s);
  // Another study seed gives other schedules.
  Protocol other = demo;
  other.study.seed += 1;
  EXPECT_NE(faceLifeOptions(other, 0).seed, a.seed);
}

}  // namespace
}  // namespace fala::stimuli
