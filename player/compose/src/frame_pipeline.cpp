#include "fala/compose/frame_pipeline.h"

#include <stdexcept>
#include <utility>

namespace fala::compose {

FramePipeline::FramePipeline(Consumer consumer, size_t depth, RepeatConsumer repeat)
    : consumer_(std::move(consumer)),
      repeat_(std::move(repeat)),
      depth_(depth < 1 ? 1 : depth),
      thread_([this] { run(); }) {}

FramePipeline::~FramePipeline() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FramePipeline::rethrowIfFailed() {
  if (failure_) std::rethrow_exception(failure_);
}

void FramePipeline::enqueue(Slot slot, render::Image* recycledInto) {
  render::Image recycled;
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return failure_ || queue_.size() < depth_; });
    rethrowIfFailed();
    queue_.push_back(std::move(slot));
    if (recycledInto && !free_.empty()) {
      recycled = std::move(free_.back());
      free_.pop_back();
    }
    ++pushed_;
  }
  changed_.notify_all();
  // A consumed frame's buffer: the renderer overwrites it in place.
  if (recycledInto) *recycledInto = std::move(recycled);
}

void FramePipeline::push(render::Image& frame) {
  enqueue(Slot{std::move(frame), false}, &frame);
}

void FramePipeline::pushRepeat() {
  if (!repeat_) throw std::logic_error("FramePipeline: pushRepeat without a repeat consumer");
  if (pushed_ == 0) throw std::logic_error("FramePipeline: pushRepeat needs a frame to repeat");
  enqueue(Slot{{}, true}, nullptr);
}

void FramePipeline::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return failure_ || (queue_.empty() && !busy_); });
  stopping_ = true;
  lock.unlock();
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  rethrowIfFailed();
}

void FramePipeline::run() {
  int64_t k = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping with nothing left
    Slot slot = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    changed_.notify_all();  // a slot is free for push()
    try {
      if (slot.repeat)
        repeat_(k++);
      else
        consumer_(k++, slot.image);
    } catch (...) {
      lock.lock();
      failure_ = std::current_exception();
      busy_ = false;
      queue_.clear();
      changed_.notify_all();
      return;
    }
    lock.lock();
    busy_ = false;
    if (!slot.repeat) free_.push_back(std::move(slot.image));
    changed_.notify_all();
  }
}

}  // namespace fala::compose
