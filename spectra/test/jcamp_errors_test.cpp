// Malformed JCAMP-DX: every case is an Errc::parse_error whose message names the file and the
// line at fault ("bad.jdx:LINE: ..."), never a crash and never a partial result.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "ramanbench/spectra/jcamp_format.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::spectra {
namespace {

using ::testing::HasSubstr;

void expect_error(std::string_view text, std::size_t line, std::string_view fragment) {
  auto r = parse_jcamp(text, "bad.jdx");
  ASSERT_FALSE(r) << "parsed " << r->size() << " block(s) from:\n" << text;
  EXPECT_EQ(r.error().code, Errc::parse_error);
  EXPECT_THAT(r.error().message, HasSubstr(fmt::format("bad.jdx:{}: ", line))) << text;
  EXPECT_THAT(r.error().message, HasSubstr(fragment)) << text;
}

// Lines 1-6 are the header; the data label is line 7, its first data line 8.
std::string file(std::string_view npoints, std::string_view data, std::string_view end = "##END=\n") {
  return fmt::format("##TITLE=bad\n##JCAMP-DX=5.01\n##XUNITS=1/CM\n##FIRSTX=1\n##LASTX=4\n{}{}{}", npoints, data, end);
}

TEST(JcampErrors, EmptyOrNotJcamp) {
  expect_error("", 1, "no JCAMP-DX block");
  expect_error("\n  \n\n", 1, "no JCAMP-DX block");
  expect_error("x,y\n1,2\n", 1, "text before the first ##TITLE=");
  expect_error("##TITLE\n", 1, "has no '='");
}

TEST(JcampErrors, TruncatedBlock) {
  expect_error(file("##NPOINTS=4\n", "##XYDATA=(X++(Y..Y))\n1 1 2 3 4\n", ""), 8, "##END= is missing");
  expect_error(file("##NPOINTS=4\n", "##XYDATA=(X++(Y..Y))\n1 1 2\n", ""), 8, "truncated");
  expect_error("##TITLE=link\n##BLOCKS=1\n##TITLE=inner\n##XUNITS=1/CM\n##XYPOINTS=(XY..XY)\n1,2\n##END=\n", 7,
               "'link' opened at line 1");
}

TEST(JcampErrors, StrayLabelsAndText) {
  expect_error("##END=\n", 1, "##END= without an open block");
  expect_error(std::string(file("", "##XYPOINTS=(XY..XY)\n1,2\n")) + "##XUNITS=1/CM\n", 9, "outside a block");
  expect_error(std::string(file("", "##XYPOINTS=(XY..XY)\n1,2\n")) + "1 2 3\n", 9, "unexpected text after ##END=");
  expect_error(file("##NPOINTS=1\n##NPOINTS=1\n", "##XYPOINTS=(XY..XY)\n1,2\n"), 7, "second ##NPOINTS=");
}

TEST(JcampErrors, CheckpointMismatch) {
  // 1 2 3 in DIF form, then the next line repeats 4 instead of 3.
  expect_error(file("##NPOINTS=4\n", "##XYDATA=(X++(Y..Y))\n1AJJ\n3DJ\n"), 9, "Y checkpoint mismatch");
  expect_error(file("##NPOINTS=4\n", "##XYDATA=(X++(Y..Y))\n1AJJ\n3JJ\n"), 9, "must repeat its last Y");
}

TEST(JcampErrors, WrongNpoints) {
  expect_error(file("##NPOINTS=5\n", "##XYDATA=(X++(Y..Y))\n1 1 2 3 4\n"), 6,
               "##NPOINTS=5 but ##XYDATA= (line 7) holds 4");
  expect_error(file("##NPOINTS=3\n", "##XYDATA=(X++(Y..Y))\n1 1 2 3 4\n"), 6, "holds 4 points");
  expect_error(file("##NPOINTS=2.5\n", "##XYPOINTS=(XY..XY)\n1,2 3,4\n"), 6, "##NPOINTS=2.5");
  expect_error(file("##NPOINTS=many\n", "##XYPOINTS=(XY..XY)\n1,2 3,4\n"), 6, "not a finite number");
}

TEST(JcampErrors, NonNumericTokens) {
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 1 2 x 4\n"), 7, "unexpected character 'x'");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 1 2\n2 3 \x01\n"), 8, "unexpected byte 0x01");
  expect_error(file("", "##XYPOINTS=(XY..XY)\n1,2\n3,four\n"), 8, "'four' is not a finite number");
  expect_error(file("", "##PEAK TABLE=(XY..XY)\n1,2\n3,-\n"), 8, "'-' is not a finite number");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\nA 1 2\n"), 7, "must start with its X value");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 + 2\n"), 7, "a sign or '.' without digits");
}

TEST(JcampErrors, NonFiniteValues) {
  expect_error(file("", "##XYPOINTS=(XY..XY)\n1,2\n3,nan\n"), 8, "'nan' is not a finite number");
  expect_error(file("", "##XYPOINTS=(XY..XY)\n1,inf\n"), 7, "'inf' is not a finite number");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 1 ? 3 4\n"), 7, "missing value");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 1 2 3 4E+999\n"), 7, "not a finite number");
  expect_error("##TITLE=t\n##XUNITS=1/CM\n##YFACTOR=1E+300\n##XYPOINTS=(XY..XY)\n1,1E+300\n##END=\n", 5,
               "not finite after applying the factors");
  expect_error("##TITLE=t\n##XUNITS=1/CM\n##FIRSTX=inf\n##LASTX=2\n##XYDATA=(X++(Y..Y))\n1 1 2\n##END=\n", 3,
               "##FIRSTX= 'inf' is not a finite number");
}

TEST(JcampErrors, MissingData) {
  expect_error("##TITLE=only a header\n##JCAMP-DX=5.01\n##XUNITS=1/CM\n##END=\n", 1, "no block holds spectral data");
  expect_error(file("##NPOINTS=4\n", ""), 6, "##NPOINTS= but the block has no ##XYDATA=");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n"), 6, "##XYDATA= holds no values");
  expect_error(file("", "##XYPOINTS=(XY..XY)\n1,2,3\n"), 7, "needs 2 numbers per entry");
  expect_error("##TITLE=t\n##XUNITS=1/CM\n##XYDATA=(X++(Y..Y))\n1 1 2\n##END=\n", 3, "needs ##FIRSTX=");
  expect_error("##TITLE=t\n##XYPOINTS=(XY..XY)\n1,2\n##END=\n", 1, "no ##XUNITS=");
}

TEST(JcampErrors, UnsupportedOrInconsistentLayout) {
  expect_error(file("", "##XYDATA=(X++(R..R))\n1 1 2 3 4\n"), 6, "only (X++(Y..Y))");
  expect_error("##TITLE=t\n##XUNITS=HZ\n##XYPOINTS=(XY..XY)\n1,2\n##END=\n", 2, "not a Raman x axis");
  expect_error("##TITLE=t\n##NTUPLES=NMR\n##END=\n", 2, "##NTUPLES= is not supported");
  expect_error("##TITLE=link\n##BLOCKS=3\n##TITLE=inner\n##XUNITS=1/CM\n##XYPOINTS=(XY..XY)\n1,2\n##END=\n##END=\n", 2,
               "##BLOCKS=3 but 1 blocks");
  expect_error(file("", "##XYPOINTS=(XY..XY)\n1,2\n3,4\n2,5\n"), 6, "not strictly monotonic");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 1 2\n10 3 4\n"), 8, "X check failed");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 T 2\n"), 7, "a DUP count must follow a value");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 J 2\n"), 7, "a DIF value needs an ordinate before it");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 1 s99999999\n"), 7, "DUP count 999999999 is out of range");
  expect_error(file("", "##XYDATA=(X++(Y..Y))\n1 1 2\n##XYPOINTS=(XY..XY)\n1,2\n"), 8, "both ##XYDATA= (line 6)");
  expect_error("##TITLE=t\n##XUNITS=1/CM\n##XFACTOR=0\n##XYPOINTS=(XY..XY)\n1,2\n##END=\n", 3, "must not be 0");
}

TEST(JcampErrors, MalformedPrivateLabels) {
  const std::string head = "##TITLE=t\n##XUNITS=1/CM\n";
  const std::string data = "##XYPOINTS=(XY..XY)\n1,2\n##END=\n";
  expect_error(head + "##$RAMANBENCH accumulations=many\n" + data, 3, "accumulations");
  expect_error(head + "##$RAMANBENCH title=\"unterminated\n" + data, 3, "must be a JSON string");
  expect_error(head + "##$RAMANBENCH=[\"only a key\"]\n" + data, 3, "JSON array");
  expect_error(head + "##$RAMANBENCH x_unit=nm\n" + data, 2, "contradicts");
}

TEST(JcampErrors, TooManyPointsInAllBlocks) {
  // Each block is within the limit, the file is not: DUP counts cannot blow up memory.
  std::string text;
  for (int b = 0; b < 3; ++b)
    text += fmt::format(
        "##TITLE=b{}\n##XUNITS=PIXELS\n##FIRSTX=0\n##LASTX=1999999\n##XYDATA=(X++(Y..Y))\n0 1T000000\n##END=\n", b);
  expect_error(text, 20, "DUP count 2000000 is out of range");
}

TEST(JcampErrors, FileErrorsNameThePath) {
  test::TempDir dir;
  auto missing = read_jcamp(dir / "none.jdx");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, Errc::not_found);
  EXPECT_THAT(missing.error().message, HasSubstr("none.jdx"));
}

}  // namespace
}  // namespace ramanbench::spectra
