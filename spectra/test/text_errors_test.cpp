// Malformed input: every reader error is an Error value with the right code and a message
// "FILE:LINE: what" naming the line at fault, never a crash or a silent partial read.
#include <gtest/gtest.h>

#include <string>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/text_format.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::spectra {
namespace {

// Asserts that parsing fails with `code` and a message starting "bad.txt:LINE: " that
// contains `needle`.
void expect_error(std::string_view text, Errc code, std::size_t line, std::string_view needle,
                  const TextReadOptions& options = {}) {
  const auto s = parse_text(text, "bad.txt", options);
  ASSERT_FALSE(s.has_value()) << "parsed: " << text;
  EXPECT_EQ(s.error().code, code) << s.error().what();
  const std::string prefix = "bad.txt:" + std::to_string(line) + ": ";
  EXPECT_TRUE(s.error().message.starts_with(prefix)) << s.error().message << " (expected prefix " << prefix << ")";
  EXPECT_NE(s.error().message.find(needle), std::string::npos) << s.error().message << " (expected " << needle << ")";
  EXPECT_EQ(s.error().message.find('\n'), std::string::npos) << "one line: " << s.error().message;
}

TEST(TextErrors, EmptyFile) {
  expect_error("", Errc::parse_error, 1, "empty file");
  expect_error("\n\n  \r\n", Errc::parse_error, 1, "empty file");
  expect_error("\xEF\xBB\xBF", Errc::parse_error, 1, "empty file");
}

TEST(TextErrors, HeaderWithoutData) {
  expect_error("# title: x\nWavenumber,Intensity\n", Errc::parse_error, 2, "no data rows");
}

TEST(TextErrors, OneColumnOnly) { expect_error("x\n1\n2\n3\n", Errc::parse_error, 2, "only one column"); }

TEST(TextErrors, NonNumericCellInTheDataBlock) {
  expect_error("x,y\n1,2\n3,abc\n5,6\n", Errc::parse_error, 3, "'abc' in column 2 ('y') is not a number");
  expect_error("1;2\n3;4x\n", Errc::parse_error, 2, "'4x' in column 2 is not a number");
  // A thousands separator is not guessed at.
  expect_error("1;2\n3;1,234.5\n", Errc::parse_error, 2, "'1,234.5'");
}

TEST(TextErrors, NanAndInfinityAreRejected) {
  expect_error("1,2\n3,nan\n", Errc::parse_error, 2, "'nan' in column 2 is not a finite number");
  expect_error("1,2\n3,inf\n", Errc::parse_error, 2, "not a finite number");
  expect_error("1,2\n3,-Infinity\n", Errc::parse_error, 2, "not a finite number");
  expect_error("1,2\n3,1e999\n", Errc::parse_error, 2, "not a finite number");
  // In the first row too: a NaN row is data to reject, not a header to skip.
  expect_error("NaN,1\n2,3\n4,5\n", Errc::parse_error, 1, "not a finite number");
}

TEST(TextErrors, RaggedRows) {
  expect_error("1,2\n3\n5,6\n", Errc::parse_error, 2, "row has 1 column, expected 2 as on line 1");
  expect_error("1,2\n3,4,5\n", Errc::parse_error, 2, "row has 3 columns, expected 2");
  expect_error("1 2\n3 4\n5\n", Errc::parse_error, 3, "row has 1 column");
  expect_error("1,2,3\n4,,6\n", Errc::parse_error, 2, "empty cell in column 2");
}

TEST(TextErrors, TextInTheMiddleOfTheDataIsNotSwallowed) {
  expect_error("1,2\n3,4\nfoo,bar\n5,6\n", Errc::parse_error, 3, "'foo,bar' is not a row of numbers");
  expect_error("1,2\n3,4\n\nEnd of data\n", Errc::parse_error, 4, "data block started on line 1");
  // A header-like row cannot hide a broken first row either.
  expect_error("x,y\n1,abc\n2,3\n", Errc::parse_error, 2, "'abc'");
}

TEST(TextErrors, FewerThanTwoRows) { expect_error("x,y\n1,2\n", Errc::parse_error, 2, "only one data row"); }

TEST(TextErrors, MissingColumnIsNotFound) {
  TextReadOptions by_name;
  by_name.y_column = std::string("Processed");
  expect_error("# c\nShift,Raw\n1,2\n3,4\n", Errc::not_found, 2,
               "no y column named 'Processed' (columns: 'Shift', 'Raw')", by_name);
  expect_error("1,2\n3,4\n", Errc::not_found, 1, "the file names no columns", by_name);
  TextReadOptions by_index;
  by_index.x_column = std::size_t{2};
  expect_error("1,2\n3,4\n", Errc::not_found, 1, "no x column 2 (0-based): the file has 2 columns", by_index);
}

TEST(TextErrors, XMustBeStrictlyMonotonic) {
  expect_error("1,1\n2,2\n1.5,3\n", Errc::parse_error, 3, "x is not strictly increasing: 1.5 after 2 on line 2");
  expect_error("3,1\n2,2\n2,3\n", Errc::parse_error, 3, "x repeats the value 2 of line 2");
}

TEST(TextErrors, RruffEndMarker) {
  expect_error("##NAMES=X\n1, 2\n3, 4\n", Errc::parse_error, 3, "without its \"##END=\" line");
  expect_error("##NAMES=X\n1, 2\n3, 4\n##END=\n\n5, 6\n", Errc::parse_error, 6, "text after the end marker");
}

TEST(TextErrors, DeclaredRowCountsAreChecked) {
  expect_error("TITLE\tx\nNPOINTS\t3\nXYDATA\n1\t2\n3\t4\n", Errc::parse_error, 2,
               "NPOINTS says 3 rows but the data block has 2");
  expect_error("File Version;BWSpec4.11_1\npixel_num;3\nPixel;Raman Shift;Dark Subtracted #1;\n0;1;2;\n1;2;3;\n",
               Errc::parse_error, 2, "pixel_num says 3 rows");
  expect_error("# RamanBench spectrum\n# points: 3\n# x_unit: cm-1\nraman_shift_cm1,intensity\n1,2\n3,4\n",
               Errc::parse_error, 2, "points says 3 rows but the data block has 2 (truncated?)");
}

TEST(TextErrors, OurOwnCsvIsReadStrictly) {
  expect_error("# RamanBench spectrum\n# points: 2\n# accumulations: many\nraman_shift_cm1,intensity\n1,2\n3,4\n",
               Errc::parse_error, 3, "accumulations");
  expect_error("# RamanBench spectrum\n# points: 2\n# x_unit: furlongs\nraman_shift_cm1,intensity\n1,2\n3,4\n",
               Errc::parse_error, 3, "x_unit");
  expect_error("# RamanBench spectrum\n# \"title: \"unterminated\nx,y\n1,2\n3,4\n", Errc::parse_error, 2,
               "malformed quoted text");
}

TEST(TextErrors, BwtekAbsoluteWavenumberIsNotARamanShift) {
  TextReadOptions o;
  o.x_column = std::string("Wavenumber");
  expect_error("File Version;BWSpec4.11_1\nPixel;Wavenumber;Dark Subtracted #1;\n0;18000;2;\n1;17990;3;\n",
               Errc::unsupported, 2, "absolute", o);
}

TEST(TextErrors, NoRowsWithBothColumnsAfterBlankCells) {
  expect_error("File Version;BWSpec4.11_1\nPixel;Raman Shift;Dark Subtracted #1;\n0; ;2;\n1;5;3;\n", Errc::parse_error,
               3, "fewer than two rows have both");
}

TEST(TextErrors, JcampIsRefusedNotMisread) {
  expect_error("##TITLE=x\n##JCAMP-DX=5.01\n##XYDATA=(X++(Y..Y))\n1 2 3 4\n##END=\n", Errc::unsupported, 1, "JCAMP-DX");
}

TEST(TextErrors, Utf16IsRefused) {
  expect_error(std::string_view("\xFF\xFE"
                                "1\0,\0"
                                "2\0",
                                8),
               Errc::parse_error, 1, "UTF-16");
}

TEST(TextErrors, ReadTextNamesTheMissingFile) {
  const auto s = read_text("/nonexistent/dir/spectrum.csv");
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().code, Errc::not_found);
  EXPECT_NE(s.error().message.find("/nonexistent/dir/spectrum.csv"), std::string::npos);
}

TEST(TextErrors, ReadTextNamesTheFileInParseErrors) {
  test::TempDir dir;
  const auto path = dir / "broken.csv";
  ASSERT_TRUE(write_file_atomic(path, "1,2\n3,x\n"));
  const auto s = read_text(path);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().code, Errc::parse_error);
  EXPECT_TRUE(s.error().message.starts_with(path.string() + ":2: ")) << s.error().message;
}

}  // namespace
}  // namespace ramanbench::spectra
