#include "fala/stimuli/set_pictures.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fala/core/error.h"
#include "fala/face/default_head.h"
#include "fala/media/clip_reader.h"
#include "fala/render/camera.h"
#include "fala/render/offscreen_renderer.h"
#include "fala/stimuli/recordings.h"

namespace fala::stimuli {

media::VideoFormat stillFormat(const Protocol& p) {
  media::VideoFormat format;
  for (const Condition& c : p.conditions)
    if (c.kind != ConditionKind::AudioOnly) {
      format.width = c.width;
      format.height = c.height;
      format.fps = media::FrameRate::fromDouble(c.fps);
      break;
    }
  return format;
}

render::Image stillFrame(StillFrame still, const media::VideoFormat& format) {
  if (still == StillFrame::Blank) {
    render::Image image{format.width, format.height, {}};
    image.rgba.assign(static_cast<size_t>(format.width) * format.height * 4, 0);
    for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
  }
  const face::DefaultHead head = face::makeDefaultHead();
  render::OffscreenOptions options;
  options.width = format.width;
  options.height = format.height;
  render::OffscreenRenderer renderer(options);
  renderer.setMesh(head.mesh);
  return renderer.render(render::frameFace(head.landmarks, renderer.aspect()));
}

media::EncodedVideo stillVideo(const render::Image& still, const media::VideoFormat& format, int64_t count,
                               StageTimes* times) {
  StageTimer timer(times, Stage::Encoding);
  // ZMBV: the picture is stored once, each further frame an empty delta (a
  // few bytes), lossless as FFV1 (docs/stimuli.md "Audio-only clips").
  media::VideoFormat zmbv = format;
  zmbv.codec = media::VideoCodec::Zmbv;
  media::VideoEncoder encoder(zmbv);
  encoder.writeFrame(still.rgba);
  for (int64_t k = 1; k < count; ++k) encoder.repeatFrame();
  tally(times, Tally::FramesEncoded);
  tally(times, Tally::FramesReused, count - 1);
  return encoder.finish();
}

media::EncodedVideo recordedVideo(const Protocol& p, size_t item, const Condition& cond, double lead_s,
                                  const media::VideoFormat& format, int64_t count, StageTimes* times) {
  const std::filesystem::path path = *recordingFiles(p, p.items[item]).video;
  std::vector<std::vector<uint8_t>> source;
  double sourceFps = 0;
  {
    StageTimer timer(times, Stage::Rendering);  // decoding the recording: the pictures of this condition
    media::ClipReader reader(path);
    const media::ClipInfo info = reader.info();
    if (info.width != cond.width || info.height != cond.height)
      throw InputError({path.string(), 0, "size"}, "the recording is " + std::to_string(info.width) + "x" +
                                                       std::to_string(info.height) + ", condition \"" +
                                                       cond.id + "\" wants " + std::to_string(cond.width) +
                                                       "x" + std::to_string(cond.height));
    for (media::VideoFrame f; reader.nextFrame(f);) source.push_back(std::move(f.rgba));
    if (source.empty()) throw InputError({path.string(), 0, ""}, "the recording has no video frames");
    sourceFps = info.fps.fps();
    tally(times, Tally::FramesRendered, static_cast<int64_t>(source.size()));
  }
  StageTimer timer(times, Stage::Encoding);
  media::VideoEncoder encoder(format);
  int64_t previous = -1;
  for (int64_t k = 0; k < count; ++k) {
    const double tau = format.fps.frameTime_s(k) - lead_s;
    const auto n = std::clamp<int64_t>(static_cast<int64_t>(std::floor(tau * sourceFps + 1e-9)), 0,
                                       static_cast<int64_t>(source.size()) - 1);
    if (n == previous) {
      encoder.repeatFrame();  // held frames: the same pixels, encoded once
      tally(times, Tally::FramesReused);
    } else {
      encoder.writeFrame(source[static_cast<size_t>(n)]);
      tally(times, Tally::FramesEncoded);
    }
    previous = n;
  }
  return encoder.finish();
}

}  // namespace fala::stimuli
