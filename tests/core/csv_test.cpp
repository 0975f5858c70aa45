// RFC 4180 CSV of core (fala/core/csv.h): the one reader and writer of every
// CSV fala reads or writes (trial tables, report tables, `session export`).
#include "fala/core/csv.h"

#include <gtest/gtest.h>

#include "fala/core/error.h"

namespace fala {
namespace {

TEST(Csv, Rfc4180QuotingCrlfAndBom) {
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

TEST(Csv, WriterRoundTrips) {
  const std::vector<std::string> fields = {"plain", "a,b", "q\"uote", "line\nbreak", ""};
  const auto rows = parseCsv(csvLine(fields), "x");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].fields, fields);
}

TEST(Csv, UnterminatedQuoteNamesItsLine) {
  try {
    parseCsv("a,b\n1,\"open\n2,3\n", "bad.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.csv");
    EXPECT_EQ(e.where().line, 2);
  }
}

TEST(Csv, FieldsAreQuotedOnlyWhereNeeded) {
  EXPECT_EQ(csvField("papa"), "papa");
  EXPECT_EQ(csvField("-12.5"), "-12.5");
  EXPECT_EQ(csvField(""), "");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvField("cr\r"), "\"cr\r\"");
  EXPECT_EQ(csvField("lf\n"), "\"lf\n\"");
  EXPECT_EQ(csvField("ʃiʃɪ"), "ʃiʃɪ");  // UTF-8 as it is
  EXPECT_EQ(csvLine({"a", "b,c", ""}), "a,\"b,c\",\n");
}

}  // namespace
}  // namespace fala
