// The pictures of a stimulus set's clips, encoded once (docs/stimuli.md §8):
// the still of audio-only conditions, an item's recorded video aligned to its
// mix. The talking head is in talking_head_frames.h.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fala/media/clip.h"
#include "fala/media/encoded_video.h"
#include "fala/render/image.h"
#include "fala/stimuli/protocol.h"
#include "fala/stimuli/stage_times.h"

namespace fala::stimuli {

/// The picture format of audio-only clips: the size and frame rate of the
/// protocol's first video or talking-head condition (640×480 at 30 fps when
/// there is none), so that the screen looks the same in every condition.
media::VideoFormat stillFormat(const Protocol& protocol);

/// The still of an audio-only condition: black, or the default head at rest.
render::Image stillFrame(StillFrame still, const media::VideoFormat& format);

/// `count` frames of the still, encoded once and its packet repeated.
media::EncodedVideo stillVideo(const render::Image& still, const media::VideoFormat& format, int64_t count,
                               StageTimes* times = nullptr);

/// The video condition of item `item`: its recording (decoded once) on the
/// mix clock. The recording's video and its WAV start at the same instant
/// (the WAV is the video's own sound track), so output frame k at k / fps
/// shows the source frame at k / fps − lead_s: floor of that time × the
/// source's fps, holding the first frame before it and the last one after
/// the recording's end (trimmed to the mix's length). InputError when the
/// recording's size is not the condition's or it has no frames.
media::EncodedVideo recordedVideo(const Protocol& protocol, size_t item, const Condition& condition,
                                  double lead_s, const media::VideoFormat& format, int64_t count,
                                  StageTimes* times = nullptr);

}  // namespace fala::stimuli
