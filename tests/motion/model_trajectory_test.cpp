// Trajectories built from the bundled viseme models on a real transcription.
#include <gtest/gtest.h>

#include "fala/motion/trajectory.h"
#include "fala/phonetics/transcription_io.h"

#include "support/test_support.h"

namespace fala::motion {
namespace {

TEST(ModelTrajectory, PaperTimingBilabialTargetsCloseTheLipsAndOthersDoNot) {
  const auto t = phonetics::readTranscription(test::sourceDir() / "data/demo/eu-falo-papa.TextGrid");
  for (const char* name : {"cdv", "civ"}) {
    const auto model = visemes::VisemeModel::builtin(name);
    const auto track = visemes::assignVisemes(t, model);
    TrajectoryOptions paper;
    paper.timing = Timing::Paper;
    const auto traj = FiducialTrajectory::build(track, paper);
    int closures = 0;
    for (const auto& s : track) {
      if (s.phone == phonetics::kPause) continue;
      const double aperture = model.lipAperture_mm(traj.at(s.target_s));
      if (s.phone == "p" || s.phone == "b" || s.phone == "m") {
        EXPECT_NEAR(aperture, 0.0, 1e-9) << name << ": [" << s.phone << "] at " << s.target_s;  // P1 meets P3
        ++closures;
      } else {
        EXPECT_GT(aperture, 0.3) << name << ": [" << s.phone << "] at " << s.target_s;
      }
    }
    EXPECT_EQ(closures, 2) << name;  // the two [p] of "papa"
    // Between the closures the lips open for [a] and never pass through each other.
    for (double time = t.start_s(); time <= t.end_s(); time += 0.001)
      EXPECT_GE(model.lipAperture_mm(traj.at(time)), -1e-9) << name << " at " << time;
  }
}

}  // namespace
}  // namespace fala::motion
