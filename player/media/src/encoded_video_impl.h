// Private: what an EncodedVideo holds (fala/media/encoded_video.h).
#pragma once

#include <cstdint>
#include <vector>

#include "fala/media/encoded_video.h"

#include "ffmpeg_util.h"

namespace fala::media {

struct CodecParametersFree {
  void operator()(AVCodecParameters* p) const { avcodec_parameters_free(&p); }
};
using CodecParametersPtr = std::unique_ptr<AVCodecParameters, CodecParametersFree>;

struct EncodedVideo::Impl {
  VideoFormat format;
  CodecParametersPtr parameters;       ///< the encoder's, extradata included
  AVRational timeBase{1, 30};          ///< of the packets' timestamps: 1/fps, frame k has pts k
  std::vector<ff::PacketPtr> packets;  ///< one per frame, in order; repeated frames share their data
  int64_t bytes = 0;
};

}  // namespace fala::media
