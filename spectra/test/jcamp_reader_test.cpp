// The JCAMP-DX reader on files as other programs write them: label spelling, comments,
// multi-line values, several blocks, LINK blocks with nested blocks, XYPOINTS and PEAK TABLE
// layouts, units and the metadata found in standard labels.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ramanbench/spectra/jcamp_format.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::spectra {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::Pair;

std::vector<Spectrum> read_ok(std::string_view text) {
  auto r = parse_jcamp(text, "r.jdx");
  EXPECT_TRUE(r) << (r ? "" : r.error().what());
  return r ? std::move(*r) : std::vector<Spectrum>{};
}

TEST(JcampReader, LabelsIgnoreCaseBlanksDashesSlashesAndUnderscores) {
  const auto s = read_ok(
      "##title= Lower case\n##jcamp-dx= 5.01\n##Data Type= RAMAN SPECTRUM\n##x units= 1/cm\n##Y_UNITS= counts\n"
      "##first x= 10\n##LAST-X= 12\n##N POINTS= 3\n##Spectrometer/Data-System= Renishaw inVia\n"
      "##xy data= (X++(Y..Y))\n10 5 6 7\n##end=\n");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].meta.title, "Lower case");
  EXPECT_EQ(s[0].meta.instrument_model, "Renishaw inVia");
  EXPECT_EQ(s[0].x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(s[0].y_label, "counts");
  EXPECT_THAT(s[0].x, ElementsAre(10, 11, 12));
}

TEST(JcampReader, CommentsMultiLineValuesCrlfAndByteOrderMark) {
  const auto s = read_ok(
      "\xEF\xBB\xBF##TITLE=first line\r\nsecond line $$ a comment\r\n$$ a whole comment line\r\n"
      "##XUNITS=NANOMETERS $$ unit\r\n##FIRSTX=500\r\n##LASTX=502\r\n##NPOINTS=3\r\n"
      "##XYDATA=(X++(Y..Y)) $$ AFFN\r\n500 1 2 $$ two values\r\n502 3\r\n##END=\r\n$$ trailing comment\r\n");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].meta.title, "first line\nsecond line");
  EXPECT_EQ(s[0].x_unit, XUnit::wavelength_nm);
  EXPECT_THAT(s[0].y, ElementsAre(1, 2, 3));
}

constexpr std::string_view k_child_a =
    "##TITLE=child A\n##JCAMP-DX=5.01\n##BLOCK_ID=1\n##XUNITS=1/CM\n##FIRSTX=1\n##LASTX=3\n##NPOINTS=3\n"
    "##XYDATA=(X++(Y..Y))\n1 10 20 30\n##END=\n";
constexpr std::string_view k_child_b =
    "##TITLE=child B\n##JCAMP-DX=5.01\n##BLOCK_ID=2\n##XUNITS=1/CM\n##NPOINTS=2\n"
    "##XYPOINTS=(XY..XY)\n100.5, 1; 101.25, 2\n##END=\n";

TEST(JcampReader, SeveralBlocksInOneFile) {
  const auto s = read_ok(std::string(k_child_a) + "\n" + std::string(k_child_b));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].meta.title, "child A");
  EXPECT_EQ(s[1].meta.title, "child B");
  EXPECT_THAT(s[1].x, ElementsAre(100.5, 101.25));
}

TEST(JcampReader, LinkBlockWithNestedBlocksGivesEachBlockWithData) {
  const std::string text = "##TITLE=a link\n##JCAMP-DX=5.01\n##DATA TYPE=LINK\n##BLOCKS=2\n" + std::string(k_child_a) +
                           std::string(k_child_b) + "##END=\n";
  const auto s = read_ok(text);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].meta.title, "child A");
  EXPECT_THAT(s[0].y, ElementsAre(10, 20, 30));
  EXPECT_EQ(s[1].meta.title, "child B");
  EXPECT_THAT(s[0].meta.extra, Contains(Pair("jcamp.BLOCK_ID", "1")));
}

TEST(JcampReader, XypointsSeparatorsAsWrittenInTheWild) {
  for (std::string_view data :
       {"1,10;2,20;3,30\n", "1 10\n2 20\n3 30\n", "1, 10 2, 20\n3, 30\n", "1\t10\n2\t20\n3\t30\n"}) {
    const auto s = read_ok("##TITLE=t\n##XUNITS=PIXELS\n##XYPOINTS=(XY..XY)\n" + std::string(data) + "##END=\n");
    ASSERT_EQ(s.size(), 1u) << data;
    EXPECT_THAT(s[0].x, ElementsAre(1, 2, 3)) << data;
    EXPECT_THAT(s[0].y, ElementsAre(10, 20, 30)) << data;
    EXPECT_EQ(s[0].x_unit, XUnit::pixel);
  }
}

TEST(JcampReader, PeakTables) {
  const auto with = read_ok(
      "##TITLE=t\n##XUNITS=1/CM\n##FIRSTX=1\n##LASTX=3\n##NPOINTS=3\n##XYDATA=(X++(Y..Y))\n1 1 2 3\n"
      "##PEAK TABLE=(XYW..XYW)\n1.5, 100, 2.5; 2.5, 50, 1\n##END=\n");
  ASSERT_EQ(with.size(), 1u);
  EXPECT_THAT(with[0].peaks, ElementsAre(PeakMark{1.5, 100, 2.5}, PeakMark{2.5, 50, 1}));
  // A peak table alone is the data (as convert-to-jcamp writes x,y lists), and scales with the factors.
  const auto alone = read_ok(
      "##TITLE=t\n##XUNITS=1/CM\n##XFACTOR=2\n##YFACTOR=0.5\n##NPOINTS=2\n##PEAK TABLE=(XY..XY)\n500 10\n700 30\n"
      "##END=\n");
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_THAT(alone[0].x, ElementsAre(1000, 1400));
  EXPECT_THAT(alone[0].y, ElementsAre(5, 15));
  EXPECT_EQ(alone[0].peaks.size(), 2u);
}

TEST(JcampReader, MicrometresAreReadAsNanometres) {
  const auto s = read_ok("##TITLE=t\n##XUNITS=MICROMETERS\n##XYPOINTS=(XY..XY)\n0.5, 1\n0.75, 2\n##END=\n");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].x_unit, XUnit::wavelength_nm);
  EXPECT_THAT(s[0].x, ElementsAre(500, 750));
}

TEST(JcampReader, StandardLabelsOfOtherProgramsBecomeMetadata) {
  const auto s = read_ok(
      "##TITLE= ethanolamine\n##JCAMP-DX= 5.01\n##DATA TYPE= RAMAN SPECTRUM\n##ORIGIN= UWI, Mona\n"
      "##OWNER= public domain\n##LONGDATE= 2012/03/09 13:08:48.0525 -0500\n##SAMPLE DESCRIPTION= neat liquid\n"
      "##DATA PROCESSING= baseline corrected\nsmoothed\n##$LASER WAVELENGTH= 785\n##XUNITS= 1/CM\n"
      "##YUNITS= RAMAN INTENSITY\n##XYPOINTS=(XY..XY)\n100, 1\n200, 2\n##END=\n");
  ASSERT_EQ(s.size(), 1u);
  const Metadata& m = s[0].meta;
  EXPECT_EQ(m.title, "ethanolamine");
  EXPECT_EQ(m.sample, "neat liquid");
  EXPECT_THAT(m.processing, ElementsAre("baseline corrected", "smoothed"));
  EXPECT_EQ(s[0].y_label, "RAMAN INTENSITY");
  EXPECT_THAT(m.extra, Contains(Pair("jcamp.ORIGIN", "UWI, Mona")));
  EXPECT_THAT(m.extra, Contains(Pair("jcamp.OWNER", "public domain")));
  EXPECT_THAT(m.extra, Contains(Pair("jcamp.LONGDATE", "2012/03/09 13:08:48.0525 -0500")));
  EXPECT_THAT(m.extra, Contains(Pair("jcamp.$LASER WAVELENGTH", "785")));
  // Written again, the standard labels come back from meta.extra.
  const std::string again = format_jcamp(s[0]);
  EXPECT_THAT(again, ::testing::HasSubstr("##ORIGIN=UWI, Mona\n##OWNER=public domain\n"));
  EXPECT_THAT(again, ::testing::HasSubstr("##LONGDATE=2012/03/09 13:08:48.0525 -0500\n"));
}

// Found by the fuzzer: a repeated label, the second one empty, must not leave a trailing
// line break that the next read would trim away.
TEST(JcampReader, RepeatedForeignLabelsKeepEveryValueAndRoundTrip) {
  const auto s = read_ok(
      "##TITLE=t\n##OWNER=\nfirst\n##OWNER=\n##OWNER=second\n##XUNITS=1/CM\n"
      "##XYPOINTS=(XY..XY)\n1,2\n##END=\n");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_THAT(s[0].meta.extra, Contains(Pair("jcamp.OWNER", "first\nsecond")));
  const auto again = read_ok(format_jcamp(s[0]));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0], s[0]);
}

TEST(JcampReader, OurPrivateLabelsOverrideTheStandardOnes) {
  Spectrum s;
  s.x = {1, 2};
  s.y = {3, 4};
  s.meta.title = "exact title";
  std::string text = format_jcamp(s);
  text.replace(text.find("##TITLE=exact title"), 19, "##TITLE=edited elsewhere");
  const auto back = read_ok(text);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].meta, s.meta);
}

// The fuzzer's seeds are meant to be valid files (each shows one feature): keep them so.
TEST(JcampReader, EveryFuzzSeedIsAValidFile) {
  const auto dir = test::test_data_dir().parent_path() / "fuzz" / "seeds" / "fuzz_jcamp";
  std::size_t seeds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".jdx") continue;
    auto r = read_jcamp(entry.path());
    EXPECT_TRUE(r) << (r ? "" : r.error().what());
    ++seeds;
  }
  EXPECT_GE(seeds, 6u);
}

}  // namespace
}  // namespace ramanbench::spectra
