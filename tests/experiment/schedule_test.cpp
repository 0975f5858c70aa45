#include "fala/experiment/schedule.h"

#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "fala/core/error.h"

namespace fala::experiment {
namespace {

// The paper's set: 27 logatomes × 5 SNRs × 3 conditions = 405 stimuli.
std::vector<Stimulus> paperSet() {
  std::vector<Stimulus> out;
  const char* conditions[] = {"A", "AV", "TH"};
  for (int i = 0; i < 27; ++i)
    for (double snr : {0.0, -6.0, -12.0, -18.0, -24.0})
      for (const char* c : conditions)
        out.push_back({"item" + std::to_string(i) + "_" + std::to_string(int(snr)) + "_" + c + ".mkv",
                       "item" + std::to_string(i), c, snr, ""});
  return out;
}

std::multiset<std::string> files(const Schedule& s) {
  std::multiset<std::string> out;
  for (const auto& t : s.trials) out.insert(t.stimulus.file);
  return out;
}

TEST(Schedule, ThousandSeedsMeetEveryConstraint) {
  const auto stimuli = paperSet();
  std::multiset<std::string> all;
  for (const auto& s : stimuli) all.insert(s.file);
  const ScheduleOptions o;  // caps of 3
  for (uint64_t seed = 1; seed <= 1000; ++seed) {
    const Schedule s = makeSchedule(stimuli, o, seed, 0);
    ASSERT_EQ(s.trials.size(), stimuli.size());
    ASSERT_EQ(files(s), all) << "not a permutation, seed " << seed;
    ASSERT_EQ(checkSchedule(s, o), "") << "seed " << seed;
    for (size_t i = 0; i < s.trials.size(); ++i) ASSERT_EQ(s.trials[i].index, static_cast<int>(i));
  }
}

TEST(Schedule, TightCapsStillMet) {
  ScheduleOptions o;
  o.maxRunCondition = 1;
  o.maxRunSnr = 1;
  for (uint64_t seed = 1; seed <= 50; ++seed)
    ASSERT_EQ(checkSchedule(makeSchedule(paperSet(), o, seed, 0), o), "");
}

TEST(Schedule, SameSeedSameScheduleOtherSeedOtherSchedule) {
  const auto stimuli = paperSet();
  const Schedule a = makeSchedule(stimuli, {}, 42, 0), b = makeSchedule(stimuli, {}, 42, 0);
  const Schedule c = makeSchedule(stimuli, {}, 43, 0);
  ASSERT_EQ(a.trials.size(), b.trials.size());
  size_t differ = 0;
  for (size_t i = 0; i < a.trials.size(); ++i) {
    EXPECT_EQ(a.trials[i].stimulus.file, b.trials[i].stimulus.file);
    differ += a.trials[i].stimulus.file != c.trials[i].stimulus.file;
  }
  EXPECT_GT(differ, a.trials.size() / 2);
}

TEST(Schedule, GoldenPrefixIsStableAcrossBuilds) {
  // The generator is our own code (SplitMix64 + Fisher–Yates), so a seed
  // reproduces a schedule on any platform and compiler. These values were
  // recorded when the algorithm was written; a change here breaks the
  // reproducibility of every stored schedule and must be a deliberate one.
  const Schedule s = makeSchedule(paperSet(), {}, 2026, 0);
  std::string prefix;
  for (int i = 0; i < 3; ++i) prefix += s.trials[i].stimulus.file + ";";
  EXPECT_EQ(prefix, "item17_0_A.mkv;item9_-24_A.mkv;item0_0_A.mkv;");
  EXPECT_EQ(subjectSeed(1, "S01"), 3166940865911702243ull);
  EXPECT_NE(subjectSeed(1, "S01"), subjectSeed(1, "S02"));
  EXPECT_NE(subjectSeed(1, "S01"), subjectSeed(2, "S01"));
}

TEST(Schedule, BlocksFollowWilliamsRows) {
  ScheduleOptions o;
  o.blockByCondition = true;
  for (int subject = 0; subject < 6; ++subject) {
    const Schedule s = makeSchedule(paperSet(), o, 7 + subject, subject);
    ASSERT_EQ(checkSchedule(s, o), "");
    ASSERT_EQ(s.blockOrder.size(), 3u);
    const auto row = williamsRow(3, subject);
    const char* names[] = {"A", "AV", "TH"};
    for (int b = 0; b < 3; ++b) EXPECT_EQ(s.blockOrder[b], names[row[b]]);
    // Each block is 135 trials of its condition, in block order.
    for (const auto& t : s.trials) EXPECT_EQ(t.stimulus.condition, s.blockOrder[t.block]);
    EXPECT_EQ(s.trials[134].block, 0);
    EXPECT_EQ(s.trials[135].block, 1);
  }
}

TEST(Williams, BalancedForCarryOver) {
  for (int n : {2, 3, 4, 5, 6}) {
    const int rows = n % 2 == 0 ? n : 2 * n;
    std::map<std::pair<int, int>, int> pairs;
    std::vector<std::vector<int>> position(n, std::vector<int>(n, 0));
    for (int r = 0; r < rows; ++r) {
      const auto row = williamsRow(n, r);
      ASSERT_EQ(std::set<int>(row.begin(), row.end()).size(), static_cast<size_t>(n));
      for (int j = 0; j + 1 < n; ++j) ++pairs[{row[j], row[j + 1]}];
      for (int j = 0; j < n; ++j) ++position[row[j]][j];
    }
    // Every ordered pair of distinct conditions follows each other equally often.
    const int expected = rows * (n - 1) / (n * (n - 1));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        if (a != b) EXPECT_EQ((pairs[{a, b}]), expected) << n << ": " << a << "->" << b;
    // Every condition appears at every position equally often.
    for (int a = 0; a < n; ++a)
      for (int j = 0; j < n; ++j) EXPECT_EQ(position[a][j], rows / n);
  }
}

TEST(Schedule, InfeasibleConstraintsAreReported) {
  // Three trials of one item and one of another cannot avoid repeats.
  std::vector<Stimulus> s = {
      {"a1", "a", "A", 0, ""}, {"a2", "a", "A", -6, ""}, {"a3", "a", "A", -12, ""}, {"b1", "b", "A", 0, ""}};
  // An input error of the protocol (exit 2), naming its [session.schedule].
  try {
    makeSchedule(s, {}, 1, 0);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "session.schedule");
    EXPECT_NE(std::string(e.what()).find("cannot be ordered"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("max_run_snr"), std::string::npos);
  }
}

}  // namespace
}  // namespace fala::experiment
