// The acceptance figures of the physiological timing on the articulation
// fixtures (tests/fixtures/articulation: 12 BP sentences at 11-15 phones/s and
// the 27 carrier logatomes, make_fixtures.py), with the bundled cdv model.
// Printed as a table, then asserted (docs/articulation.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "fala/motion/articulation_report.h"
#include "fala/phonetics/transcription_io.h"

#include "support/test_support.h"

namespace fala::motion {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> fixtures(const char* folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(test::fixture(std::string("articulation/") + folder)))
    if (e.path().extension() == ".txt") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

struct Measured {
  fs::path file;
  visemes::VisemeTrack track;
  ArticulationFigures figures;
};

Measured measure(const fs::path& file, Timing timing) {
  const auto model = visemes::VisemeModel::builtin("cdv");
  Measured m{file, visemes::assignVisemes(phonetics::readTranscription(file), model), {}};
  TrajectoryOptions o;
  o.timing = timing;
  m.figures = measureArticulation(FiducialTrajectory::build(m.track, o), m.track);
  return m;
}

bool isBilabialStop(const ContactFigures& c) {
  return c.kind == "bilabial";
}

void checkFigures(const Measured& m) {
  const ArticulationFigures& f = m.figures;
  const std::string name = m.file.filename().string();
  EXPECT_LE(f.points[visemes::P3].transitionP99_mm_s, 300.0) << name;
  EXPECT_LE(f.points[visemes::P3].peakSpeed_mm_s, 400.0) << name;
  for (int p : {visemes::P1, visemes::P2, visemes::P4})
    EXPECT_LE(f.points[static_cast<size_t>(p)].peakSpeed_mm_s, 200.0) << name << " P" << p + 1;
  EXPECT_LE(f.maxFrameApertureChange_mm, 5.0) << name << " at " << f.maxFrameApertureChangeAt_s;
  for (const ContactFigures& c : f.contacts) {
    if (!isBilabialStop(c)) continue;
    const std::string where = name + " [" + c.phone + "] at " + std::to_string(c.start_s);
    EXPECT_GE(c.shareInContact, 0.8) << where;
    ASSERT_TRUE(c.onsetOffset_s) << where << ": no contact";
    if (!c.closedFromRest) {  // after a silence the lips are already together at rest
      EXPECT_GE(*c.onsetOffset_s, -0.020) << where;
      EXPECT_LE(*c.onsetOffset_s, 0.020) << where;
    }
    if (c.releasedInto) {
      EXPECT_GE(*c.releaseOffset_s, -0.020) << where;
      EXPECT_LE(*c.releaseOffset_s, 0.020) << where;
    }
    if (c.end_s - c.start_s >= 0.070) {
      EXPECT_GE(c.closedFrames, 2) << where;
    }
  }
}

void printRow(const Measured& m) {
  const ArticulationFigures& f = m.figures;
  double minShare = 1, worstOnset = 0, worstRelease = 0;
  int bilabials = 0;
  for (const ContactFigures& c : f.contacts) {
    if (!isBilabialStop(c)) continue;
    ++bilabials;
    minShare = std::min(minShare, c.shareInContact);
    if (c.onsetOffset_s && !c.closedFromRest && std::abs(*c.onsetOffset_s) > std::abs(worstOnset))
      worstOnset = *c.onsetOffset_s;
    if (c.releaseOffset_s && c.releasedInto && std::abs(*c.releaseOffset_s) > std::abs(worstRelease))
      worstRelease = *c.releaseOffset_s;
  }
  std::printf(
      "%-12s P1 %4.0f P2 %4.0f P3 %4.0f (p99 %4.0f) P4 %4.0f mm/s | frame dA %4.1f mm | shortest %5.1f ms |"
      " [pbm] %d, min share %.2f, onset %+5.1f ms, release %+5.1f ms\n",
      m.file.filename().string().c_str(), f.points[0].peakSpeed_mm_s, f.points[1].peakSpeed_mm_s,
      f.points[2].peakSpeed_mm_s, f.points[2].transitionP99_mm_s, f.points[3].peakSpeed_mm_s,
      f.maxFrameApertureChange_mm, 1e3 * f.shortestTransition_s, bilabials, bilabials ? minShare : 0.0,
      1e3 * worstOnset, 1e3 * worstRelease);
}

TEST(ArticulationFixtures, PhysiologicalTimingMeetsTheFiguresOnSentencesAndLogatomes) {
  int files = 0;
  for (const char* folder : {"sentences", "logatomes"}) {
    std::printf("-- %s, cdv, physiological timing\n", folder);
    for (const fs::path& file : fixtures(folder)) {
      const Measured m = measure(file, Timing::Physiological);
      printRow(m);
      checkFigures(m);
      ++files;
    }
  }
  EXPECT_EQ(files, 12 + 27);
}

TEST(ArticulationFixtures, PaperTimingFailsThemAsTheIssueMeasured) {
  // The paper's timing on the same sentences: the figures that made the
  // physiological timing necessary (shown, and the test proves the check bites).
  double worstP3 = 0;
  int unheld = 0, bilabials = 0;
  std::printf("-- sentences, cdv, paper timing\n");
  for (const fs::path& file : fixtures("sentences")) {
    const Measured m = measure(file, Timing::Paper);
    printRow(m);
    worstP3 = std::max(worstP3, m.figures.points[visemes::P3].peakSpeed_mm_s);
    for (const ContactFigures& c : m.figures.contacts)
      if (isBilabialStop(c)) ++bilabials, unheld += c.shareInContact < 0.8;
  }
  EXPECT_GT(worstP3, 400.0);
  EXPECT_GT(unheld, bilabials / 2);
}

}  // namespace
}  // namespace fala::motion
