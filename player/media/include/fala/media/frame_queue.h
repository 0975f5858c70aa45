// Decode-ahead of a clip's video for audio-locked playback.
//
// A background thread decodes frames in order into a bounded queue, so the
// GUI thread never waits on the decoder. Each GUI tick asks for the frame of
// the current audio time t: frame k = floor(t × fps + 1e-9) (the 1e-9 frame
// tolerance makes t = k / fps land on k). Frames before k that were never
// handed out are dropped and counted; they are skipped, never shown late.
// Pixel buffers circulate between the consumer and the decoder (the frame a
// consumer passes in is given back for reuse), so playback allocates nothing.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "fala/media/clip_reader.h"

namespace fala::media {

enum class FrameStatus {
  New,       ///< `out` holds frame k, to be shown now
  Same,      ///< frame k was already handed out (or t < 0): keep showing it
  NotReady,  ///< the decoder has not reached frame k yet (a late frame)
  End        ///< k is past the clip's last frame
};

class FrameQueue {
 public:
  /// Opens the clip (InputError as ClipReader) and starts decoding ahead, at
  /// most `capacity` frames (≥ 1) beyond what the consumer has taken.
  explicit FrameQueue(const std::filesystem::path& clip, size_t capacity = 8);
  /// The same from a clip already opened (nothing decoded from it yet).
  explicit FrameQueue(std::unique_ptr<ClipReader> reader, size_t capacity = 8);
  ~FrameQueue();
  FrameQueue(const FrameQueue&) = delete;
  FrameQueue& operator=(const FrameQueue&) = delete;

  const ClipInfo& info() const { return info_; }

  /// The frame for audio time t_s (see the file comment). With maxWait > 0
  /// the call waits up to that long for a frame not yet decoded. The buffer
  /// `out` held before a New frame goes back to the decoder for reuse.
  /// Rethrows a decoding error from the background thread.
  FrameStatus frameFor(double t_s, VideoFrame& out,
                       std::chrono::microseconds maxWait = std::chrono::microseconds(0));

  int64_t dropped() const;       ///< frames skipped, never handed out
  int64_t presented() const;     ///< frames handed out with FrameStatus::New
  int64_t notReady() const;      ///< calls that found frame k not yet decoded
  size_t queued() const;         ///< frames decoded and waiting
  bool decoderFinished() const;  ///< the last frame has been decoded (or decoding failed)
  /// Waits until the decoder is held back by a full queue (capacity frames
  /// waiting and the next one decoded) or has finished, at most `timeout`;
  /// true when it is held back. Lets tests see the bound without sleeping.
  bool waitUntilDecoderWaits(std::chrono::milliseconds timeout) const;

 private:
  void decodeLoop();

  std::unique_ptr<ClipReader> reader_;
  ClipInfo info_;
  size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable spaceFreed_, frameAdded_;
  mutable std::condition_variable decoderWaits_;
  std::deque<VideoFrame> queue_;
  std::vector<VideoFrame> spare_;  // buffers handed back by the consumer
  bool stop_ = false;
  bool finished_ = false;
  bool waitingForSpace_ = false;  // the decoder holds a decoded frame and waits for space
  std::exception_ptr error_;
  int64_t lastHanded_ = -1;
  int64_t dropped_ = 0, presented_ = 0, notReady_ = 0;
  std::thread worker_;  // last: started once everything above exists
};

}  // namespace fala::media
