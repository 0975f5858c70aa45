// Rendered frames of the physiological timing on the articulation fixtures'
// sentences (tests/fixtures/articulation/sentences): the frame at the middle
// of every [p b m] shows closed lips on the pixels — no more dark inner mouth
// than at rest — and no frame of any sentence has the lips passing through
// each other in the deformed mesh.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "fala/compose/face_view.h"
#include "fala/compose/talking_head.h"
#include "fala/face/lip_contact.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/render/image_measures.h"

#include "compose_test_util.h"

namespace fala::test {
namespace {
namespace fs = std::filesystem;

std::vector<fs::path> sentences() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fixture("articulation/sentences"))) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool bilabial(const visemes::VisemeSegment& s) {
  return s.contact == visemes::Viseme::Contact::Bilabial;
}

TEST(ArticulationFrames, EveryBilabialShowsClosedLipsAtItsMiddle) {
  compose::TalkingHead head(compose::loadHead("default"), compose::FrameSize{640, 480});
  const render::PixelRect mouth = compose::mouthRegion(head.camera(), 640, 480, head.head().landmarks);
  const render::Image rest = head.renderPosture(visemes::Posture{});
  const size_t darkRest = render::darkPixelCount(rest.rgba, rest.width, rest.height, mouth);
  // The same allowance as DefaultHeadMouth: 0.2 % of the mouth rectangle more than at rest.
  const double allowed = static_cast<double>(darkRest) + 0.002 * mouth.width * mouth.height;
  const auto model = visemes::VisemeModel::builtin("cdv");
  int closures = 0;
  for (const fs::path& file : sentences()) {
    const visemes::VisemeTrack track = visemes::assignVisemes(phonetics::readTranscription(file), model);
    const auto tr = motion::FiducialTrajectory::build(track);
    for (const auto& s : track) {
      if (!bilabial(s)) continue;
      const double mid = 0.5 * (s.start_s + s.end_s);
      const render::Image img = head.renderPosture(tr.at(mid));
      const size_t dark = render::darkPixelCount(img.rgba, img.width, img.height, mouth);
      EXPECT_LE(static_cast<double>(dark), allowed) << file.filename() << " [" << s.phone << "] at " << mid
                                                    << ": " << dark << " dark px, rest " << darkRest;
      ++closures;
    }
  }
  std::printf("%d bilabials in %zu sentences, dark px at rest %zu (allowed %.0f)\n", closures,
              sentences().size(), darkRest, allowed);
  EXPECT_GE(closures, 30);
}

TEST(ArticulationFrames, NoFrameHasTheLipsPassingThroughEachOther) {
  const compose::Head head = compose::loadHead("default");
  const face::FaceRig rig(head.mesh, head.landmarks);
  const auto model = visemes::VisemeModel::builtin("cdv");
  face::HeadMesh deformed;
  double worst = 0;
  int frames = 0;
  for (const fs::path& file : sentences()) {
    const visemes::VisemeTrack track = visemes::assignVisemes(phonetics::readTranscription(file), model);
    const auto tr = motion::FiducialTrajectory::build(track);
    for (int64_t k = 0; motion::frameTime(k, 30) <= track.back().end_s; ++k, ++frames) {
      rig.deform(tr.at(motion::frameTime(k, 30)), deformed);
      const double overlap = face::lipOverlap_mm(rig, deformed);
      EXPECT_LE(overlap, 0.1) << file.filename() << " frame " << k;
      worst = std::max(worst, overlap);
    }
  }
  std::printf("%d frames, largest lip overlap %.3f mm\n", frames, worst);
  // The check bites: without the face's contact the aimed overlap shows.
  face::RigOptions paper;
  paper.lipContact = false;
  const face::FaceRig through(head.mesh, head.landmarks, paper);
  visemes::Posture aimed = model.viseme("p1").target;
  aimed.p[visemes::P1].y -= 0.75, aimed.p[visemes::P3].y += 0.75;
  through.deform(aimed, deformed);
  EXPECT_GT(face::lipOverlap_mm(through, deformed), 0.5);
  rig.deform(aimed, deformed);
  EXPECT_LE(face::lipOverlap_mm(rig, deformed), 0.1);
}

}  // namespace
}  // namespace fala::test
