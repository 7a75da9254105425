// The shared text helpers: what each reader relied on when it had its own copy.
#include <gtest/gtest.h>

#include "ramanbench/base/statistics.hpp"
#include "ramanbench/base/text.hpp"

using namespace ramanbench::base;

TEST(Text, TrimTakesOnlyTheCharactersAsked) {
  EXPECT_EQ(trim(" \t a b \r"), "a b");
  EXPECT_EQ(trim("\n a \n"), "\n a \n");  // LF is not in the default set
  EXPECT_EQ(trim("\n a \v", k_white_space), "a");
  EXPECT_EQ(trim("\t a \r", k_blanks), "a \r");
  EXPECT_EQ(trim(" \t "), "");
  EXPECT_EQ(trim(""), "");
}

TEST(Text, SplitLinesKnowsEveryLineEndAndCountsFromOne) {
  const auto lines = split_lines("a\nb\r\nc\rd\n");
  ASSERT_EQ(lines.size(), 4u);
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(lines[i].number, i + 1);
  EXPECT_EQ(lines[0].text, "a");
  EXPECT_EQ(lines[1].text, "b");
  EXPECT_EQ(lines[2].text, "c");
  EXPECT_EQ(lines[3].text, "d");
  EXPECT_TRUE(split_lines("").empty());
  const auto blank = split_lines("\n\nx");
  ASSERT_EQ(blank.size(), 3u);
  EXPECT_EQ(blank[2].text, "x");
  EXPECT_EQ(blank[2].number, 3u);
}

TEST(Text, FieldsAreSplitAndTrimmed) {
  const auto f = split_on(" 1, 2 ,,3\r", ',');
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], "1");
  EXPECT_EQ(f[1], "2");
  EXPECT_EQ(f[2], "");
  EXPECT_EQ(f[3], "3");
  EXPECT_EQ(split_on("", ',').size(), 1u);
  const auto w = split_blanks("  a\t b  c ");
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[2], "c");
}

TEST(Text, ParseFiniteRefusesWhatIsNotOneFiniteNumber) {
  EXPECT_EQ(parse_finite(" +1.5e3 "), 1500.0);
  EXPECT_EQ(parse_finite("-0.25"), -0.25);
  for (const char* bad : {"", " ", "nan", "inf", "-inf", "1e999", "1.0x", "1 2", "+"})
    EXPECT_FALSE(parse_finite(bad)) << bad;
}

TEST(Statistics, MedianOfOddEvenAndNoValues) {
  EXPECT_EQ(median({3, 1, 2}), 2.0);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(median({7}), 7.0);
  EXPECT_EQ(median({}), 0.0);
}
