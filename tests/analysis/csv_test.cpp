#include "fala/analysis/csv.h"

#include <gtest/gtest.h>

#include "fala/analysis/trials.h"
#include "fala/core/error.h"

namespace fala::analysis {
namespace {

TEST(AnalysisCsv, Rfc4180QuotingCrlfAndBom) {
  const auto rows = parseCsv(
      "\xEF\xBB\xBF"
      "a,b\r\n\"x,1\",\"say \"\"hi\"\"\"\r\n\"two\nlines\",z\r\n\r\nlast,",
      "f.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"x,1", "say \"hi\""}));
  EXPECT_EQ(rows[2].fields, (std::vector<std::string>{"two\nlines", "z"}));
  EXPECT_EQ(rows[2].line, 3);
  EXPECT_EQ(rows[3].line, 6);  // the blank line 5 is skipped, the embedded line break counted
  EXPECT_EQ(rows[3].fields, (std::vector<std::string>{"last", ""}));
}

TEST(AnalysisCsv, WriterRoundTrips) {
  const std::vector<std::string> fields = {"plain", "a,b", "q\"uote", "line\nbreak", ""};
  const auto rows = parseCsv(csvLine(fields), "x");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].fields, fields);
}

TEST(AnalysisCsv, UnterminatedQuoteNamesItsLine) {
  try {
    parseCsv("a,b\n1,\"open\n2,3\n", "bad.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.csv");
    EXPECT_EQ(e.where().line, 2);
  }
}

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
