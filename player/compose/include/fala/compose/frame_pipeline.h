// Two-stage frame pipeline: the GL thread renders frame k+1 while a consumer
// (the FFV1 encoder, a PNG writer) works on frame k on its own thread. On a
// 2-core machine this overlaps encoding with rasterisation (docs/clips.md,
// "Speed"). Frames keep their order; the consumer sees each exactly once. A
// frame that repeats the previous one's pixels is queued as a mark, without
// pixels (pushRepeat), so that nothing is rendered, copied or encoded twice.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "fala/render/image.h"

namespace fala::compose {

class FramePipeline {
 public:
  /// Called on the pipeline's thread with frame k = 0, 1, 2 … in order.
  using Consumer = std::function<void(int64_t k, const render::Image& frame)>;
  /// Called on the pipeline's thread for frame k showing exactly frame k − 1's pixels.
  using RepeatConsumer = std::function<void(int64_t k)>;

  /// Starts the consumer thread; at most `depth` frames wait for it (≥ 1).
  /// Without `repeat`, pushRepeat() is a std::logic_error.
  explicit FramePipeline(Consumer consumer, size_t depth = 2, RepeatConsumer repeat = {});
  /// Stops the thread without consuming what is still queued (an error path:
  /// call finish() for a complete run).
  ~FramePipeline();
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  /// Queues `frame` as the next frame, blocking while `depth` frames wait. The
  /// frame's pixels move into the queue and `frame` gets a recycled buffer of
  /// the same size back (no allocation per frame). Rethrows, on this thread, an
  /// exception the consumer threw.
  void push(render::Image& frame);
  /// Queues the next frame as a repeat of the previous one (std::logic_error
  /// before any frame or without a RepeatConsumer).
  void pushRepeat();
  /// Waits until every pushed frame has been consumed, then stops the thread.
  /// Rethrows the consumer's exception, if any.
  void finish();

  int64_t framesPushed() const { return pushed_; }

 private:
  struct Slot {
    render::Image image;  // empty for a repeat
    bool repeat = false;
  };
  void run();
  void rethrowIfFailed();
  void enqueue(Slot slot, render::Image* recycledInto);

  Consumer consumer_;
  RepeatConsumer repeat_;
  size_t depth_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Slot> queue_;
  std::vector<render::Image> free_;  // consumed frames, reused by push()
  bool stopping_ = false;
  bool busy_ = false;  // the consumer holds a frame
  std::exception_ptr failure_;
  int64_t pushed_ = 0;
  std::thread thread_;  // last: starts after every member above exists
};

}  // namespace fala::compose
