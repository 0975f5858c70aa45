// The talking-head pictures of one item, rendered once and kept in memory so
// that every SNR's clip of the item gets the same frames (docs/stimuli.md §8).
#pragma once

#include <cstdint>
#include <vector>

#include "fala/compose/talking_head.h"
#include "fala/media/clip.h"
#include "fala/phonetics/phone.h"
#include "fala/visemes/viseme.h"

namespace fala::stimuli {

/// The transcription moved later by `offset_s` (the noise lead-in), so that its
/// times are on the clock of the noisy mix rather than of the clean speech.
phonetics::Transcription shiftedTranscription(const phonetics::Transcription& t, double offset_s);

/// Frames 0 … count−1 of the head speaking `transcription` (mix clock): frame k
/// shows the trajectory's posture at k / fps seconds. RGBA8, top row first,
/// width × height × 4 bytes each (≈ 1.2 MB at 640×480).
std::vector<std::vector<uint8_t>> renderTalkingHeadFrames(compose::TalkingHead& head,
                                                          const phonetics::Transcription& transcription,
                                                          const visemes::VisemeModel& model,
                                                          media::FrameRate fps, int64_t count);

}  // namespace fala::stimuli
