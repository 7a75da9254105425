// Syntax features of the delimited-text reader: separators, decimal commas, comments,
// header rows, line ends, BOM, quoting, column choice and x units.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ramanbench/spectra/text_format.hpp"

namespace ramanbench::spectra {
namespace {

Spectrum parse_ok(std::string_view text, const TextReadOptions& options = {}) {
  auto s = parse_text(text, "t.csv", options);
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().what());
  return s ? *s : Spectrum{};
}

TextTable table_ok(std::string_view text) {
  auto t = parse_text_table(text, "t.csv");
  EXPECT_TRUE(t.has_value()) << (t ? "" : t.error().what());
  return t ? *t : TextTable{};
}

using V = std::vector<double>;

TEST(TextReader, CommaSeparatedWithHeaderRow) {
  const auto t = table_ok("x,y\n1,10\n2,20\n");
  EXPECT_EQ(t.flavour, "csv");
  EXPECT_EQ(t.column_names, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(t.columns, (std::vector<V>{{1, 2}, {10, 20}}));
  EXPECT_EQ(t.row_lines, (std::vector<std::size_t>{2, 3}));
  const auto s = parse_ok("x,y\n1,10\n2,20\n");
  EXPECT_EQ(s.x, (V{1, 2}));
  EXPECT_EQ(s.y, (V{10, 20}));
  EXPECT_EQ(s.x_unit, XUnit::raman_shift_cm1);  // unknown name: the default
  EXPECT_EQ(s.y_label, "y");
}

// Issue 16: a name row with another separator than the rows (x,y above space- or tab-
// separated numbers, or "x y" above tabs) names the columns; it is not a metadata key.
TEST(TextReader, NameRowWithAnotherSeparatorNamesTheColumns) {
  for (const char* text :
       {"x,y\n100 5\n101 6\n", "x,y\n100\t5\n101\t6\n", "x y\n100\t5\n101\t6\n", "x;y\n100,5\n101,6\n"}) {
    const auto t = table_ok(text);
    EXPECT_EQ(t.column_names, (std::vector<std::string>{"x", "y"})) << text;
    EXPECT_TRUE(t.header_fields.empty()) << text << ": " << t.header_fields.front().first;
    const auto s = parse_ok(text);
    EXPECT_TRUE(s.meta.extra.empty()) << text << ": " << s.meta.extra.begin()->first;
    EXPECT_EQ(s.y, (V{5, 6})) << text;
  }
  // Words with spaces above comma rows stay a header line, not two column names.
  const auto prose = table_ok("Polystyrene reference\n100,5\n101,6\n");
  EXPECT_EQ(prose.column_names, (std::vector<std::string>{"", ""}));
}

TEST(TextReader, HeaderlessWhitespaceDefaultsToRamanShiftAndCounts) {
  const auto t = table_ok("100   1.5\n  200\t2.5  \n");
  EXPECT_EQ(t.flavour, "whitespace");
  EXPECT_EQ(t.column_names, (std::vector<std::string>{"", ""}));
  const auto s = parse_ok("100   1.5\n  200\t2.5  \n");
  EXPECT_EQ(s.x, (V{100, 200}));
  EXPECT_EQ(s.y, (V{1.5, 2.5}));
  EXPECT_EQ(s.x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(s.y_label, "counts");
}

TEST(TextReader, TabSeparatedWithNamedColumns) {
  const auto s = parse_ok("Raman shift (cm-1)\tIntensity (a.u.)\n100\t1\n101\t2\n");
  EXPECT_EQ(s.x, (V{100, 101}));
  EXPECT_EQ(s.y_label, "Intensity (a.u.)");
  EXPECT_EQ(table_ok("a\tb\n1\t2\n3\t4\n").flavour, "tsv");
}

TEST(TextReader, SemicolonsWithDecimalCommas) {
  const auto s = parse_ok("Wavelength;Intensity\n500,5;1,25\n501,5;-2\n502;3,5e2\n");
  EXPECT_EQ(s.x, (V{500.5, 501.5, 502}));
  EXPECT_EQ(s.y, (V{1.25, -2, 350}));
  EXPECT_EQ(s.x_unit, XUnit::wavelength_nm);
}

TEST(TextReader, TabsWithDecimalCommas) { EXPECT_EQ(parse_ok("1,5\t2,5\n3,5\t4,5\n").x, (V{1.5, 3.5})); }

TEST(TextReader, SeparatorIsTheOneUnderWhichTheFirstRowReads) {
  const auto t = table_ok("1 ;\t2,5\n3\t; 4\n");
  EXPECT_EQ(t.flavour, "csv");
  EXPECT_EQ(t.columns, (std::vector<V>{{1, 3}, {2.5, 4}}));
}

TEST(TextReader, EuropeanWhitespaceFileUsesDecimalCommas) {
  const auto t = table_ok("1,5 2,5\n3,5 4,25\n");
  EXPECT_EQ(t.flavour, "whitespace");
  EXPECT_EQ(t.columns, (std::vector<V>{{1.5, 3.5}, {2.5, 4.25}}));
}

TEST(TextReader, CommaSeparatedFileNeverReadsDecimalCommas) {
  const auto t = table_ok("1,5,2\n3,5,4\n");
  EXPECT_EQ(t.columns, (std::vector<V>{{1, 3}, {5, 5}, {2, 4}}));
}

TEST(TextReader, CommentLinesBeforeAndInsideTheDataAreSkipped) {
  const auto s = parse_ok(
      "# a comment\n% matlab comment\n; ini comment\n// c comment\n"
      "1,2\n# between rows\n3,4\n% more\n// more\n\n5,6\n\n\n");
  EXPECT_EQ(s.x, (V{1, 3, 5}));
}

TEST(TextReader, SemicolonLinesAreCommentsInCommaFiles) { EXPECT_EQ(parse_ok("1,2\n; note\n3,4\n").x, (V{1, 3})); }

TEST(TextReader, CommentKeyValuesBecomeMetadata) {
  const auto text =
      "# laser wavelength: 785 nm\n# sample: calcite\n# operator = Ann\n# integration time: 2 s\n"
      "# Just prose without a pair\n1 2\n3 4\n";
  const auto t = table_ok(text);
  EXPECT_EQ(
      t.header_fields,
      (std::vector<Field>{
          {"laser wavelength", "785 nm"}, {"sample", "calcite"}, {"operator", "Ann"}, {"integration time", "2 s"}}));
  const auto s = parse_ok(text);
  EXPECT_EQ(s.meta.excitation_nm, 785.0);
  EXPECT_EQ(s.meta.sample, "calcite");
  ASSERT_TRUE(s.meta.integration_time.has_value());
  EXPECT_EQ(s.meta.integration_time->count(), 2000.0);
  EXPECT_EQ(s.meta.extra, (std::map<std::string, std::string>{{"operator", "Ann"}}));
}

TEST(TextReader, UncommentedKeyValueRowsBeforeTheHeaderRow) {
  const auto s = parse_ok("Serial Number,SN-1\nLaser Power mW,12.5\nNote,\"a, b\"\n\nPixel,Counts\n0,5\n1,6\n");
  EXPECT_EQ(s.meta.instrument_serial, "SN-1");
  EXPECT_EQ(s.meta.laser_power_mw, 12.5);
  EXPECT_EQ(s.meta.extra.at("Note"), "a, b");
  EXPECT_EQ(s.x_unit, XUnit::pixel);
  EXPECT_EQ(s.y_label, "Counts");
}

TEST(TextReader, NumpyStyleCommentedHeaderNamesTheColumns) {
  const auto t = table_ok("# wavenumber intensity\n100 1\n200 2\n");
  EXPECT_EQ(t.column_names, (std::vector<std::string>{"wavenumber", "intensity"}));
}

TEST(TextReader, Utf8BomIsIgnored) {
  const auto t = table_ok("\xEF\xBB\xBFx,y\n1,2\n3,4\n");
  EXPECT_EQ(t.column_names, (std::vector<std::string>{"x", "y"}));
}

TEST(TextReader, LineEndsLfCrlfCrAndNoFinalNewline) {
  for (const char* text : {"x,y\n1,2\n3,4\n", "x,y\r\n1,2\r\n3,4\r\n", "x,y\r1,2\r3,4\r", "x,y\n1,2\r\n3,4"}) {
    const auto t = table_ok(text);
    EXPECT_EQ(t.columns, (std::vector<V>{{1, 3}, {2, 4}})) << text;
    EXPECT_EQ(t.row_lines, (std::vector<std::size_t>{2, 3})) << text;
  }
}

TEST(TextReader, TrailingSeparatorsAreIgnored) {
  EXPECT_EQ(table_ok("a,b,\n1,2,\n3,4,\n").columns.size(), 2u);
  EXPECT_EQ(table_ok("a;b;\n1;2;\n3;4;\n").columns.size(), 2u);
  EXPECT_EQ(table_ok("1\t2\t\n3\t4\t\n").columns.size(), 2u);
}

TEST(TextReader, QuotedCells) {
  const auto t = table_ok("\"Raman Shift, cm-1\",\"Intensity\"\n\"100\",\"5\"\n\"101\",\"6\"\n");
  EXPECT_EQ(t.column_names, (std::vector<std::string>{"Raman Shift, cm-1", "Intensity"}));
  EXPECT_EQ(t.columns, (std::vector<V>{{100, 101}, {5, 6}}));
}

TEST(TextReader, NumberSyntax) {
  const auto t = table_ok("+1,.5\n2,-.25\n3e2,1E-3\n4.,-0\n");
  EXPECT_EQ(t.columns, (std::vector<V>{{1, 2, 300, 4}, {0.5, -0.25, 1e-3, 0}}));
}

TEST(TextReader, ColumnsByNameCaseInsensitiveAndByIndex) {
  const auto text = "Shift,Intensity A,Intensity B\n100,1,10\n200,2,20\n";
  TextReadOptions by_name;
  by_name.y_column = std::string("INTENSITY b");
  EXPECT_EQ(parse_ok(text, by_name).y, (V{10, 20}));
  TextReadOptions by_index;
  by_index.x_column = std::size_t{1};
  by_index.y_column = std::size_t{2};
  const auto s = parse_ok(text, by_index);
  EXPECT_EQ(s.x, (V{1, 2}));
  EXPECT_EQ(s.y, (V{10, 20}));
  EXPECT_EQ(s.y_label, "Intensity B");
  EXPECT_EQ(parse_ok(text).y, (V{1, 2}));  // default: the second column
}

TEST(TextReader, DefaultYIsTheFirstColumnWhenXIsTheSecond) {
  TextReadOptions o;
  o.x_column = std::size_t{1};
  const auto s = parse_ok("5,1\n6,2\n", o);
  EXPECT_EQ(s.x, (V{1, 2}));
  EXPECT_EQ(s.y, (V{5, 6}));
}

TEST(TextReader, XUnitFromColumnNameAndOverride) {
  EXPECT_EQ(parse_ok("Wavelength (nm),I\n500,1\n501,2\n").x_unit, XUnit::wavelength_nm);
  EXPECT_EQ(parse_ok("wavelength_nm,I\n500,1\n501,2\n").x_unit, XUnit::wavelength_nm);
  EXPECT_EQ(parse_ok("Pixel,I\n0,1\n1,2\n").x_unit, XUnit::pixel);
  EXPECT_EQ(parse_ok("Raman Shift,I\n0,1\n1,2\n").x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(parse_ok("Wavenumber,I\n0,1\n1,2\n").x_unit, XUnit::raman_shift_cm1);
  EXPECT_EQ(parse_ok("# x_unit: nm\n1,2\n3,4\n").x_unit, XUnit::wavelength_nm);
  TextReadOptions o;
  o.x_unit = XUnit::pixel;
  EXPECT_EQ(parse_ok("Wavelength,I\n500,1\n501,2\n", o).x_unit, XUnit::pixel);
}

TEST(TextReader, DescendingXKeepsTheFileOrder) {
  const auto s = parse_ok("300,1\n200,2\n100,3\n");
  EXPECT_EQ(s.x, (V{300, 200, 100}));
  EXPECT_EQ(s.y, (V{1, 2, 3}));
}

TEST(TextReader, LabSpecHeaderIsTheHoribaFlavour) {
  const auto text =
      "#Acq. time (s)=\t10\n#Accumulations=\t2\n#Laser (nm)=\t532.17\n#Title=\tmy sample\n"
      "#Detector temperature (\xC2\xB0"
      "C)=\t-60.5\n#Instrument=\tLabRAM HR\n#Full time(mm:ss)=\t4:00\n"
      "#Acquired=\t01.02.2024 10:11:12\n#Wave\t#Intensity\n100\t1\n101\t2\n";
  const auto t = table_ok(text);
  EXPECT_EQ(t.flavour, "horiba");
  EXPECT_EQ(t.column_names, (std::vector<std::string>{"Wave", "Intensity"}));
  const auto s = parse_ok(text);
  EXPECT_EQ(s.meta.integration_time->count(), 10000.0);
  EXPECT_EQ(s.meta.accumulations, 2);
  EXPECT_EQ(s.meta.excitation_nm, 532.17);
  EXPECT_EQ(s.meta.title, "my sample");
  EXPECT_EQ(s.meta.detector_temperature_c, -60.5);
  EXPECT_EQ(s.meta.instrument_model, "LabRAM HR");
  EXPECT_EQ(s.meta.timestamp_utc, "2024-02-01T10:11:12");
  EXPECT_EQ(s.meta.extra, (std::map<std::string, std::string>{{"Full time(mm:ss)", "4:00"}}));
}

TEST(TextReader, ManyColumnsAndTenThousandRows) {
  std::string text = "x,a,b,c\n";
  for (int i = 0; i < 10000; ++i) text += std::to_string(i) + ",1.5,-2e3," + std::to_string(i % 7) + "\n";
  const auto t = table_ok(text);
  ASSERT_EQ(t.columns.size(), 4u);
  EXPECT_EQ(t.columns[0].size(), 10000u);
  EXPECT_EQ(t.columns[3][9999], 9999 % 7);
  EXPECT_EQ(t.row_lines.back(), 10001u);
}

}  // namespace
}  // namespace ramanbench::spectra
