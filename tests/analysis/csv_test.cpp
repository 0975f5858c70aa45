// The trial table read from CSV: required and optional columns, errors at row and column.
#include <gtest/gtest.h>

#include "fala/analysis/trials.h"
#include "fala/core/error.h"

namespace fala::analysis {
namespace {

SourceLocation errorOf(const std::string& text) {
  try {
    parseTrialsCsv(text, "t.csv");
  } catch (const InputError& e) {
    return e.where();
  }
  ADD_FAILURE() << "expected InputError for:\n" << text;
  return {};
}

TEST(AnalysisTrials, ReadsRequiredAndOptionalColumns) {
  const auto set = parseTrialsCsv(
      "extra,subject,condition,snr_db,item,correct,response,rt_ms\n"
      "x,S1,A,-12,papɐ,1,papɐ,812.5\n"
      "y,\"S,2\",AV,-24.0,tatɐ,0,none,\n",
      "t.csv");
  ASSERT_EQ(set.trials.size(), 2u);
  EXPECT_TRUE(set.hasResponse);
  EXPECT_EQ(set.trials[1].subject, "S,2");
  EXPECT_DOUBLE_EQ(set.trials[1].snr_db, -24.0);
  EXPECT_FALSE(set.trials[1].correct);
  EXPECT_EQ(set.trials[1].response, "none");
  EXPECT_EQ(set.trials[1].line, 3);
  ASSERT_TRUE(set.trials[0].rt_ms.has_value());
  EXPECT_DOUBLE_EQ(*set.trials[0].rt_ms, 812.5);
  EXPECT_FALSE(set.trials[1].rt_ms.has_value());
}

TEST(AnalysisTrials, ErrorsNameRowAndColumn) {
  const std::string header = "subject,condition,snr_db,item,correct\n";
  auto where = errorOf(header + "S1,A,-12,pipɪ,1\nS1,A,loud,pipɪ,1\n");
  EXPECT_EQ(where.line, 3);
  EXPECT_EQ(where.key, "snr_db");
  where = errorOf(header + "S1,A,-12,pipɪ,yes\n");
  EXPECT_EQ(where.line, 2);
  EXPECT_EQ(where.key, "correct");
  where = errorOf(header + "S1,,-12,pipɪ,1\n");
  EXPECT_EQ(where.key, "condition");
  where = errorOf(header + "S1,A,-12,pipɪ\n");
  EXPECT_EQ(where.line, 2);
  where = errorOf("subject,condtion,snr_db,item,correct\n");
  EXPECT_EQ(where.key, "condition");
  EXPECT_EQ(where.line, 1);
  where = errorOf("");
  EXPECT_EQ(where.file, "t.csv");
}

TEST(AnalysisTrials, MisspelledColumnSuggestsTheRightOne) {
  try {
    parseTrialsCsv("subject,condtion,snr_db,item,correct\n", "t.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the header has \"condtion\""), std::string::npos) << e.what();
  }
}

TEST(AnalysisTrials, UnsupportedFileTypeIsAnInputError) {
  EXPECT_THROW(readTrials("study.xlsx"), InputError);
}

}  // namespace
}  // namespace fala::analysis
