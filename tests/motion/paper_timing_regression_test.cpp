// `--timing paper` reproduces what fala computed before the physiological
// timing existed: the SHA-256 of `fala trajectory --fps 1000` for every
// articulation fixture and both models, written by that earlier binary
// (tests/fixtures/articulation/paper_reference/sha256.txt). The e2e test
// PaperTiming.ReproducesTheDemoTableThroughTheBinary checks the same through
// the command for the demo.
#include <fstream>

#include <gtest/gtest.h>

#include "fala/core/files.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/transcription_io.h"

#include "support/test_support.h"

namespace fala::motion {
namespace {

TEST(PaperTiming, ReproducesTheTrajectoriesOfBefore) {
  std::ifstream in(test::fixture("articulation/paper_reference/sha256.txt"));
  std::string model, file, hash;
  int checked = 0;
  TrajectoryOptions paper;
  paper.timing = Timing::Paper;
  while (in >> model >> file >> hash) {
    const auto t = phonetics::readTranscription(test::sourceDir() / file);
    const auto track = visemes::assignVisemes(t, visemes::VisemeModel::builtin(model));
    const std::string csv =
        trajectoryCsv(FiducialTrajectory::build(track, paper), 1000, framesCovering(t.end_s(), 1000));
    EXPECT_EQ(sha256Hex(csv), hash) << model << " " << file;
    ++checked;
  }
  EXPECT_EQ(checked, 2 * (1 + 12 + 27));
}

}  // namespace
}  // namespace fala::motion
