// Audio-locked clip playback for the voting window, and the A/V log of each
// play (docs/session-gui.md "A/V sync").
//
// Frame k of a clip is due when the audio clock (fala::media::AudioPlayer,
// seconds heard) reaches k / fps. The window asks for the next frame a little
// before it is due, uploads it once, draws, and swaps when the clock reaches
// its time; the clock read just after the swap returns is the frame's
// presentation time. Per frame: offset = |presentation − k / fps|; a frame is
// late when presentation − k / fps > one frame period, dropped when never shown.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fala/experiment/stimulus.h"
#include "fala/media/clip.h"
#include "fala/media/clip_reader.h"

namespace fala::experiment {

/// What one play of a clip measured (stored with the trial's Response).
struct PlaybackReport {
  double avOffsetMean_ms = 0;  ///< mean |presentation − k/fps| over shown frames
  double avOffsetMax_ms = 0;
  int lateFrames = 0;     ///< shown more than one frame period after k/fps
  int droppedFrames = 0;  ///< never shown
  int shownFrames = 0;
  std::string frameLog;  ///< JSON [[k, presentation ms on the audio clock], …]; dropped frames absent
};

/// One frame's presentation: k and the audio clock when it appeared (s; < 0: never).
struct FrameRecord {
  int64_t k = 0;
  double shown_s = -1;
};

/// The report of a play from its frame records (pure; tested directly).
PlaybackReport summarizePlayback(const std::vector<FrameRecord>& frames, media::FrameRate fps);

/// What the trial flow needs from a player (faked in tests).
class ClipPlayer {
 public:
  virtual ~ClipPlayer() = default;
  /// Opens the stimulus (may take a while: called during the inter-trial interval).
  virtual void load(const Stimulus& stimulus) = 0;
  /// Plays the loaded clip from its start.
  virtual void play() = 0;
  /// True from play() until the audio has played to its end.
  virtual bool playing() = 0;
  virtual void stop() = 0;
  /// The report of the last play.
  virtual PlaybackReport report() const = 0;
};

/// The real player: audio through OpenAL Soft, video decoded ahead by
/// media::FrameQueue. The window drives the frames (see the file comment).
class AvClipPlayer : public ClipPlayer {
 public:
  explicit AvClipPlayer(std::filesystem::path stimulusDir);
  ~AvClipPlayer() override;

  void load(const Stimulus& stimulus) override;
  void play() override;
  bool playing() override;
  void stop() override;
  PlaybackReport report() const override;

  /// play() was called but the audio waits for frame 0 to be on screen: the
  /// window draws frame 0 (firstFrame), then calls startAudio() and swaps.
  bool armed() const { return armed_; }
  /// Frame 0, waiting up to a second for the decoder. False if the clip has no frame.
  bool firstFrame(media::VideoFrame& out);
  void startAudio();
  /// The audio clock, seconds (0 before startAudio).
  double clock_s() const;
  /// When the next frame not yet shown is due (s), or < 0 when none is left.
  double nextDue_s() const;
  /// The frame for audio time max(clock, next due): true with `out` set when a
  /// new frame is to be shown (frames skipped on the way are dropped).
  bool nextFrame(media::VideoFrame& out);
  /// The frame k handed out last appeared at audio time `clock_s`.
  void presented(int64_t k, double clock_s);
  double framePeriod_s() const;
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::filesystem::path dir_;
  std::unique_ptr<Impl> impl_;
  bool armed_ = false;
};

}  // namespace fala::experiment
