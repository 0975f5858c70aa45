#include "fala/compose/frame_pipeline.h"

#include <utility>

namespace fala::compose {

FramePipeline::FramePipeline(Consumer consumer, size_t depth)
    : consumer_(std::move(consumer)), depth_(depth < 1 ? 1 : depth), thread_([this] { run(); }) {}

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

void FramePipeline::push(render::Image& frame) {
  render::Image recycled;
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return failure_ || queue_.size() < depth_; });
    rethrowIfFailed();
    queue_.push_back(std::move(frame));
    if (!free_.empty()) {
      recycled = std::move(free_.back());
      free_.pop_back();
    }
    ++pushed_;
  }
  changed_.notify_all();
  frame = std::move(recycled);  // a consumed frame's buffer: the renderer overwrites it in place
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
    render::Image frame = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    changed_.notify_all();  // a slot is free for push()
    try {
      consumer_(k++, frame);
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
    free_.push_back(std::move(frame));
    changed_.notify_all();
  }
}

}  // namespace fala::compose
