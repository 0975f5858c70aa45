#include "fala/experiment/playback.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "fala/media/audio_player.h"
#include "fala/media/frame_queue.h"

namespace fala::experiment {
namespace fs = std::filesystem;

PlaybackReport summarizePlayback(const std::vector<FrameRecord>& frames, media::FrameRate fps) {
  PlaybackReport r;
  const double period_s = fps.frameTime_s(1);
  double sum_ms = 0;
  std::string log = "[";
  for (const FrameRecord& f : frames) {
    if (f.shown_s < 0) {
      ++r.droppedFrames;
      continue;
    }
    const double late_s = f.shown_s - fps.frameTime_s(f.k);  // > 0: after its time
    const double offset_ms = std::abs(late_s) * 1000.0;
    sum_ms += offset_ms;
    r.avOffsetMax_ms = std::max(r.avOffsetMax_ms, offset_ms);
    if (late_s > period_s) ++r.lateFrames;
    char entry[64];
    std::snprintf(entry, sizeof entry, "%s[%lld,%.2f]", r.shownFrames ? "," : "", static_cast<long long>(f.k),
                  f.shown_s * 1000.0);
    log += entry;
    ++r.shownFrames;
  }
  r.avOffsetMean_ms = r.shownFrames ? sum_ms / r.shownFrames : 0.0;
  r.frameLog = log + "]";
  return r;
}

struct AvClipPlayer::Impl {
  fs::path path;
  media::ClipInfo info;
  media::AudioBuffer audio;
  std::unique_ptr<media::AudioPlayer> player;
  std::unique_ptr<media::FrameQueue> queue;
  bool queueUsed = false;  // a FrameQueue only goes forward: a replay needs a fresh one
  bool audioStarted = false;
  int64_t lastHanded = -1;
  std::vector<FrameRecord> frames;

  void freshQueue() {
    queue = std::make_unique<media::FrameQueue>(path, 8);
    queueUsed = false;
  }
};

AvClipPlayer::AvClipPlayer(fs::path stimulusDir) : dir_(std::move(stimulusDir)) {}
AvClipPlayer::~AvClipPlayer() = default;

void AvClipPlayer::load(const Stimulus& stimulus) {
  auto next = std::make_unique<Impl>();
  next->path = dir_ / stimulus.file;
  {
    media::ClipReader reader(next->path);
    next->info = reader.info();
    next->audio = reader.readAudio();
  }
  next->player = std::make_unique<media::AudioPlayer>(next->audio);
  next->freshQueue();
  impl_ = std::move(next);
  armed_ = false;
}

void AvClipPlayer::play() {
  Impl& m = *impl_;
  if (m.player->isPlaying()) m.player->stop();
  if (m.queueUsed) m.freshQueue();
  m.audioStarted = false;
  m.lastHanded = -1;
  m.frames.assign(static_cast<size_t>(m.info.frameCount), FrameRecord{});
  for (size_t k = 0; k < m.frames.size(); ++k) m.frames[k].k = static_cast<int64_t>(k);
  armed_ = true;
}

bool AvClipPlayer::firstFrame(media::VideoFrame& out) {
  Impl& m = *impl_;
  m.queueUsed = true;
  const media::FrameStatus s = m.queue->frameFor(0.0, out, std::chrono::milliseconds(1000));
  if (s != media::FrameStatus::New) return false;
  m.lastHanded = out.index;
  return true;
}

void AvClipPlayer::startAudio() {
  impl_->player->start();
  impl_->audioStarted = true;
  armed_ = false;
}

bool AvClipPlayer::playing() {
  if (!impl_) return false;
  if (armed_) return true;
  return impl_->audioStarted && impl_->player->isPlaying();
}

void AvClipPlayer::stop() {
  if (!impl_) return;
  impl_->player->stop();
  impl_->audioStarted = false;
  armed_ = false;
}

PlaybackReport AvClipPlayer::report() const {
  if (!impl_) return {};
  return summarizePlayback(impl_->frames, impl_->info.fps);
}

double AvClipPlayer::clock_s() const {
  return impl_ && impl_->audioStarted ? impl_->player->clock_s() : 0.0;
}

double AvClipPlayer::nextDue_s() const {
  const int64_t k = impl_->lastHanded + 1;
  return k < impl_->info.frameCount ? impl_->info.fps.frameTime_s(k) : -1.0;
}

bool AvClipPlayer::nextFrame(media::VideoFrame& out) {
  Impl& m = *impl_;
  const double due = nextDue_s();
  if (due < 0) return false;
  m.queueUsed = true;
  const double t = std::max(clock_s(), due);
  if (m.queue->frameFor(t, out) != media::FrameStatus::New) return false;
  m.lastHanded = out.index;
  return true;
}

void AvClipPlayer::presented(int64_t k, double clock) {
  if (k >= 0 && k < static_cast<int64_t>(impl_->frames.size()))
    impl_->frames[static_cast<size_t>(k)].shown_s = clock;
}

double AvClipPlayer::framePeriod_s() const {
  return impl_->info.fps.frameTime_s(1);
}
int AvClipPlayer::width() const {
  return impl_->info.width;
}
int AvClipPlayer::height() const {
  return impl_->info.height;
}

}  // namespace fala::experiment
