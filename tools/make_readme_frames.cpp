// Writes the README's two frames of the default head (docs/images/): the cdv
// model's [a] and [u] targets (the postures of the paper's Fig. 12), rendered
// by the clip path at 640x480 and cropped around the face.
//
//   build-x/tools/make_readme_frames docs/images
#include <cstdio>
#include <exception>
#include <filesystem>

#include "fala/compose/face_view.h"
#include "fala/compose/talking_head.h"
#include "fala/render/image.h"
#include "fala/visemes/viseme.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <folder>\n", argv[0]);
    return 2;
  }
  try {
    using namespace fala;
    compose::TalkingHead head(compose::loadHead("default"), compose::FrameSize{640, 480});
    const visemes::VisemeModel model = visemes::VisemeModel::builtin("cdv");
    const render::PixelRect face = compose::faceRegion(head.camera(), 640, 480, head.head().landmarks, 3.0);
    for (const char* v : {"a", "u"}) {
      const std::filesystem::path out =
          std::filesystem::path(argv[1]) / (std::string("default-head-") + v + ".png");
      render::writePng(out, compose::crop(head.renderPosture(model.viseme(v).target), face));
      std::printf("wrote %s (%dx%d)\n", out.c_str(), face.width, face.height);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_readme_frames: %s\n", e.what());
    return 2;
  }
}
