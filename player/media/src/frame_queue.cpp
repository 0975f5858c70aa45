// FrameQueue: a decoder thread ahead of an audio-clocked consumer.
#include "fala/media/frame_queue.h"

#include <cmath>
#include <stdexcept>

namespace fala::media {

FrameQueue::FrameQueue(const std::filesystem::path& clip, size_t capacity)
    : FrameQueue(std::make_unique<ClipReader>(clip), capacity) {}

FrameQueue::FrameQueue(std::unique_ptr<ClipReader> reader, size_t capacity)
    : reader_(std::move(reader)), info_(reader_->info()), capacity_(capacity) {
  if (capacity_ < 1) throw std::invalid_argument("FrameQueue: capacity must be ≥ 1");
  worker_ = std::thread([this] { decodeLoop(); });
}

FrameQueue::~FrameQueue() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  spaceFreed_.notify_all();
  worker_.join();
}

void FrameQueue::decodeLoop() {
  for (;;) {
    VideoFrame frame;
    {
      std::lock_guard lock(mutex_);
      if (!spare_.empty()) {
        frame = std::move(spare_.back());
        spare_.pop_back();
      }
    }
    bool more = false;
    try {
      more = reader_->nextFrame(frame);  // outside the lock: the consumer never waits on this
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      finished_ = true;
      frameAdded_.notify_all();
      decoderWaits_.notify_all();
      return;
    }
    std::unique_lock lock(mutex_);
    if (!more) {
      finished_ = true;
      frameAdded_.notify_all();
      decoderWaits_.notify_all();
      return;
    }
    if (!stop_ && queue_.size() >= capacity_) {
      waitingForSpace_ = true;
      decoderWaits_.notify_all();
      spaceFreed_.wait(lock, [this] { return stop_ || queue_.size() < capacity_; });
      waitingForSpace_ = false;
    }
    if (stop_) return;
    queue_.push_back(std::move(frame));
    frameAdded_.notify_all();
  }
}

FrameStatus FrameQueue::frameFor(double t_s, VideoFrame& out, std::chrono::microseconds maxWait) {
  const int64_t k =
      t_s < 0.0 ? -1 : static_cast<int64_t>(std::floor(t_s * info_.fps.num / info_.fps.den + 1e-9));
  const auto deadline = std::chrono::steady_clock::now() + maxWait;
  std::unique_lock lock(mutex_);
  if (error_) std::rethrow_exception(error_);
  if (k <= lastHanded_) return FrameStatus::Same;
  if (k >= info_.frameCount) {  // past the end: whatever was not handed out is dropped
    dropped_ += info_.frameCount - 1 - lastHanded_;
    lastHanded_ = info_.frameCount - 1;
    queue_.clear();
    stop_ = true;
    spaceFreed_.notify_all();
    return FrameStatus::End;
  }
  for (;;) {
    while (!queue_.empty() && queue_.front().index < k) {
      queue_.pop_front();
      ++dropped_;
      spaceFreed_.notify_all();
    }
    if (!queue_.empty()) {
      if (queue_.front().index > k) return FrameStatus::Same;  // a gap in the stream: keep the last frame
      std::swap(out, queue_.front());
      // The consumer's previous buffer, now at the front, goes back to the decoder.
      if (queue_.front().rgba.capacity() > 0 && spare_.size() < 4)
        spare_.push_back(std::move(queue_.front()));
      queue_.pop_front();
      spaceFreed_.notify_all();
      lastHanded_ = k;
      ++presented_;
      return FrameStatus::New;
    }
    if (error_) std::rethrow_exception(error_);
    if (finished_) return FrameStatus::End;
    if (frameAdded_.wait_until(lock, deadline) == std::cv_status::timeout && queue_.empty() && !finished_) {
      ++notReady_;
      return FrameStatus::NotReady;
    }
  }
}

int64_t FrameQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}
int64_t FrameQueue::presented() const {
  std::lock_guard lock(mutex_);
  return presented_;
}
int64_t FrameQueue::notReady() const {
  std::lock_guard lock(mutex_);
  return notReady_;
}
size_t FrameQueue::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}
bool FrameQueue::decoderFinished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

bool FrameQueue::waitUntilDecoderWaits(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  // The flag stays set until the decoder wakes: held back means it and a full queue.
  const auto heldBack = [this] { return waitingForSpace_ && queue_.size() >= capacity_; };
  decoderWaits_.wait_for(lock, timeout, [&] { return heldBack() || finished_; });
  return heldBack();
}

}  // namespace fala::media
