// JSON spectrum files and sidecars: exact round trip, clear errors.
#include <gtest/gtest.h>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/json_format.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {
Spectrum sample_spectrum() {
  Spectrum s;
  s.x_unit = XUnit::wavelength_nm;
  for (int i = 0; i < 50; ++i) {
    s.x.push_back(800.0 + i / 3.0);
    s.y.push_back(1000.0 / (1.0 + i) + 1e-9 * i);
  }
  s.meta.title = "t";
  s.meta.excitation_nm = 785.0;
  s.meta.integration_time = Milliseconds(100.25);
  s.meta.processing = {"dark"};
  s.meta.extra = {{"a", "b"}};
  s.peaks = {{801.0, 500.0, 1.25}};
  return s;
}
}  // namespace

TEST(JsonFormat, RoundTripIsExact) {
  test::TempDir dir;
  const Spectrum s = sample_spectrum();
  ASSERT_TRUE(write_json(dir / "s.json", s, JsonContent::with_data));
  auto back = read_json(dir / "s.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(*back, s);
}

TEST(JsonFormat, SidecarHasMetadataButNoData) {
  const auto j = to_json(sample_spectrum(), JsonContent::metadata_only);
  EXPECT_FALSE(j.contains("x"));
  EXPECT_EQ(j["points"], 50);
  EXPECT_EQ(j["metadata"]["excitation_nm"], 785.0);
  EXPECT_EQ(j["x_unit"], "nm");
}

TEST(JsonFormat, ErrorsNameTheFileAndField) {
  auto r = parse_json("{\"format\": \"ramanbench.spectrum\", \"x_unit\": \"nm\", \"x\": [1, 2], \"y\": [1, \"a\"]}",
                      "bad.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("bad.json"), std::string::npos);
  EXPECT_NE(r.error().message.find("y[1]"), std::string::npos);
  r = parse_json("{\"format\": 3}", "bad.json");
  ASSERT_FALSE(r);
  r = parse_json("{\"format\": \"ramanbench.spectrum\", \"x_unit\": \"nm\", \"x\": [1, 2], \"y\": [1]}", "b.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("b.json"), std::string::npos);
  r = parse_json("{\"format\": \"ramanbench.spectrum\", \"x_unit\": \"nm\", \"metadata\": {\"accumulations\": 0}}",
                 "c.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("accumulations"), std::string::npos);
  // Found by fuzz_json: a number too large for a double is a parse error, not an exception.
  r = parse_json("22000000E000000000000032456887999427015:2", "e.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("e.json"), std::string::npos);
  r = parse_json("{\"format\": ", "d.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::parse_error);
}

TEST(AtomicFile, ReplacesWholeFileAndLeavesNoTemporary) {
  test::TempDir dir;
  const auto p = dir / "f.txt";
  ASSERT_TRUE(write_file_atomic(p, "first version, longer"));
  ASSERT_TRUE(write_file_atomic(p, "second"));
  EXPECT_EQ(*read_file(p), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, UnwritableFolderIsAnErrorNamingThePath) {
  auto r = write_file_atomic("/nonexistent-folder/x.csv", "data");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::io_error);
  EXPECT_NE(r.error().message.find("/nonexistent-folder/x.csv"), std::string::npos);
  auto m = read_file("/nonexistent-folder/x.csv");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().code, Errc::not_found);
}
