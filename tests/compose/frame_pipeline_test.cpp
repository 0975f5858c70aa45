#include "fala/compose/frame_pipeline.h"

#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace fala::compose {
namespace {

render::Image frameNumbered(int64_t k) {
  render::Image image;
  image.width = 2, image.height = 1;
  image.rgba.assign(8, static_cast<uint8_t>(k & 0xFF));
  return image;
}

TEST(FramePipeline, ConsumesEveryFrameOnceInOrderOnAnotherThread) {
  std::vector<int64_t> seen;
  std::vector<uint8_t> firstBytes;
  std::thread::id consumerThread;
  FramePipeline pipeline([&](int64_t k, const render::Image& f) {
    consumerThread = std::this_thread::get_id();
    seen.push_back(k);
    firstBytes.push_back(f.rgba.at(0));
  });
  for (int64_t k = 0; k < 300; ++k) {
    render::Image f = frameNumbered(k);
    pipeline.push(f);
  }
  pipeline.finish();
  ASSERT_EQ(seen.size(), 300u);
  for (int64_t k = 0; k < 300; ++k) {
    EXPECT_EQ(seen[k], k);
    EXPECT_EQ(firstBytes[k], static_cast<uint8_t>(k & 0xFF))
        << "frame " << k << " arrived with its own pixels";
  }
  EXPECT_NE(consumerThread, std::this_thread::get_id());
  EXPECT_EQ(pipeline.framesPushed(), 300);
}

TEST(FramePipeline, RepeatsKeepTheirPlaceInTheOrder) {
  std::vector<int64_t> frames, repeats;
  std::vector<uint8_t> firstByte;
  FramePipeline pipeline(
      [&](int64_t k, const render::Image& f) { frames.push_back(k), firstByte.push_back(f.rgba[0]); }, 1,
      [&](int64_t k) { repeats.push_back(k); });
  EXPECT_THROW(pipeline.pushRepeat(), std::logic_error);  // nothing to repeat yet
  // 0 1 1 1 4 4 : frames 0, 1, 4 rendered, 2, 3, 5 repeated.
  for (int64_t k : {0, 1, -1, -1, 4, -1}) {
    if (k < 0) {
      pipeline.pushRepeat();
    } else {
      render::Image f = frameNumbered(k);
      pipeline.push(f);
    }
  }
  pipeline.finish();
  EXPECT_EQ(frames, (std::vector<int64_t>{0, 1, 4}));
  EXPECT_EQ(firstByte, (std::vector<uint8_t>{0, 1, 4}));
  EXPECT_EQ(repeats, (std::vector<int64_t>{2, 3, 5}));
  EXPECT_EQ(pipeline.framesPushed(), 6);
}

TEST(FramePipeline, RepeatWithoutARepeatConsumerIsRefused) {
  FramePipeline pipeline([](int64_t, const render::Image&) {});
  render::Image f = frameNumbered(0);
  pipeline.push(f);
  EXPECT_THROW(pipeline.pushRepeat(), std::logic_error);
  pipeline.finish();
}

TEST(FramePipeline, PixelsMoveIntoTheQueueNotCopied) {
  const uint8_t* consumedData = nullptr;
  FramePipeline pipeline([&](int64_t, const render::Image& f) { consumedData = f.rgba.data(); });
  render::Image f = frameNumbered(7);
  const uint8_t* pushedData = f.rgba.data();
  pipeline.push(f);
  EXPECT_TRUE(f.rgba.empty()) << "no consumed buffer exists yet to hand back";
  pipeline.finish();
  EXPECT_EQ(consumedData, pushedData) << "the consumer saw the very buffer that was pushed";
}

TEST(FramePipeline, AConsumerErrorReachesThePushingThread) {
  FramePipeline pipeline([](int64_t k, const render::Image&) {
    if (k == 5) throw std::runtime_error("disk full at frame 5");
  });
  bool thrown = false;
  try {
    for (int64_t k = 0; k < 1000; ++k) {
      render::Image f = frameNumbered(k);
      pipeline.push(f);
    }
    pipeline.finish();
  } catch (const std::runtime_error& e) {
    thrown = true;
    EXPECT_STREQ(e.what(), "disk full at frame 5");
  }
  EXPECT_TRUE(thrown);
}

TEST(FramePipeline, DestroyedWithoutFinishStopsCleanly) {
  int consumed = 0;
  {
    FramePipeline pipeline([&](int64_t, const render::Image&) { ++consumed; }, 3);
    for (int64_t k = 0; k < 3; ++k) {
      render::Image f = frameNumbered(k);
      pipeline.push(f);
    }
  }  // an error path: queued frames may be dropped, the thread must end
  EXPECT_LE(consumed, 3);
}

}  // namespace
}  // namespace fala::compose
