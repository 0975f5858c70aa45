// The talking-head pictures of one item, rendered and encoded once so that
// every SNR's clip of the item gets the same video packets (docs/stimuli.md §8).
#pragma once

#include <cstdint>

#include "fala/compose/talking_head.h"
#include "fala/media/clip.h"
#include "fala/media/encoded_video.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/phone.h"
#include "fala/stimuli/stage_times.h"
#include "fala/visemes/viseme.h"

namespace fala::stimuli {

/// The transcription moved later by `offset_s` (the noise lead-in), so that its
/// times are on the clock of the noisy mix rather than of the clean speech.
phonetics::Transcription shiftedTranscription(const phonetics::Transcription& t, double offset_s);

/// Frames 0 … count−1 of the head speaking `transcription` (mix clock), FFV1
/// encoded: frame k shows the trajectory's posture at k / fps seconds. A frame
/// whose posture equals the previous frame's (the rest before the speech and
/// after it, held targets) is neither rendered nor encoded again: it reuses
/// the previous frame's packet, the renderer being a function of the posture
/// (and of the face-life frame of `life`, which must then be equal too)
/// (test TalkingHeadVideo.DecodesToTheFramesRenderedOneByOne).
media::EncodedVideo renderTalkingHeadVideo(compose::TalkingHead& head,
                                           const phonetics::Transcription& transcription,
                                           const visemes::VisemeModel& model,
                                           const media::VideoFormat& format, int64_t count,
                                           const motion::TrajectoryOptions& trajectory = {},
                                           StageTimes* times = nullptr,
                                           const motion::FaceLifeSchedule* life = nullptr);

}  // namespace fala::stimuli
