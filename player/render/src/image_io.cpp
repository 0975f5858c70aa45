// PNG output and image input through OpenImageIO.
#include <string>

#include <OpenImageIO/imageio.h>

#include "fala/core/error.h"
#include "fala/core/files.h"
#include "fala/render/image.h"

namespace fala::render {

void writePng(const std::filesystem::path& path, std::span<const uint8_t> rgba, int width, int height) {
  if (width <= 0 || height <= 0 || rgba.size() != static_cast<size_t>(width) * height * 4) {
    throw InputError({path.string(), 0, ""}, "an RGBA8 image of width*height*4 bytes");
  }
  AtomicOutput output(path);
  // By format name: the temporary's extension is not ".png".
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw SystemError("OpenImageIO has no PNG writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  // Our RGB is not premultiplied by alpha: tell the writer, so it stores the bytes as given.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(output.tempPath().string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgba.data()) ||
      !out->close()) {
    throw SystemError("cannot write PNG " + path.string() + ": " + out->geterror());
  }
  output.commit();
}

Image readImage(const std::filesystem::path& path) {
  // Return the stored bytes: no premultiplication of RGB by alpha on read.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in)
    throw InputError({path.string(), 0, ""}, "an image file OpenImageIO can read (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  const int channels = spec.nchannels;
  if (image.width <= 0 || image.height <= 0 || channels < 1) {
    throw InputError({path.string(), 0, ""}, "an image with pixels");
  }
  std::vector<uint8_t> raw(static_cast<size_t>(image.width) * image.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, raw.data())) {
    throw InputError({path.string(), 0, ""}, "readable pixel data (" + in->geterror() + ")");
  }
  image.rgba.resize(static_cast<size_t>(image.width) * image.height * 4);
  for (size_t i = 0, n = static_cast<size_t>(image.width) * image.height; i < n; ++i) {
    const uint8_t* s = raw.data() + i * channels;
    uint8_t* d = image.rgba.data() + i * 4;
    const bool grey = channels < 3;
    d[0] = s[0];
    d[1] = grey ? s[0] : s[1];
    d[2] = grey ? s[0] : s[2];
    d[3] = channels == 2 ? s[1] : channels >= 4 ? s[3] : 255;
  }
  return image;
}

}  // namespace fala::render
