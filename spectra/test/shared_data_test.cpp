// The 31 real spectra in ../shared/data/raman: every xy/ file and every orig/ file loads with
// read_text, has the point count and x range of manifest.json, and each original gives the
// same x and y as its derived xy file (README derivation). Skips when ../shared is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/text_format.hpp"
#include "ramanbench/test_support.hpp"

namespace ramanbench::spectra {
namespace {

namespace fs = std::filesystem;

struct Entry {
  std::string orig, xy;
  std::size_t n = 0;
  double xmin = 0, xmax = 0;
};

std::vector<Entry> load_manifest(const fs::path& raman) {
  std::ifstream in(raman / "manifest.json");
  const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  std::vector<Entry> out;
  if (!j.is_array()) return out;
  for (const auto& e : j)
    out.push_back({e.at("orig").get<std::string>(), e.at("xy").get<std::string>(), e.at("n").get<std::size_t>(),
                   e.at("xmin").get<double>(), e.at("xmax").get<double>()});
  return out;
}

// The xy files print 6 significant digits: a value there is within half a unit of the 6th
// digit of the exact one.
bool same_to_6_digits(double printed, double exact) {
  return std::abs(printed - exact) <= 5e-6 * std::abs(exact) * (1 + 1e-9);
}

Spectrum read_ok(const fs::path& path) {
  auto s = read_text(path);
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().what());
  return s ? *s : Spectrum{};
}

std::string flavour_of(const fs::path& path) {
  auto text = read_file(path);
  if (!text) return "unreadable";
  auto t = parse_text_table(*text, path.string());
  return t ? t->flavour : t.error().what();
}

class SharedData : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto shared = test::shared_dir();
    if (!shared) RAMANBENCH_MISSING("../shared (set RAMANBENCH_SHARED_DIR)");
    raman_ = *shared / "data" / "raman";
    manifest_ = load_manifest(raman_);
    ASSERT_EQ(manifest_.size(), 31u) << "manifest.json";
  }
  fs::path raman_;
  std::vector<Entry> manifest_;
};

TEST_F(SharedData, EveryXyFileHasTheManifestPointCountAndRange) {
  std::set<std::string> listed;
  for (const Entry& e : manifest_) {
    SCOPED_TRACE(e.xy);
    listed.insert(e.xy);
    const Spectrum s = read_ok(raman_ / e.xy);
    ASSERT_EQ(s.size(), e.n);
    EXPECT_EQ(s.x_unit, XUnit::raman_shift_cm1);
    EXPECT_TRUE(same_to_6_digits(s.x.front(), e.xmin)) << s.x.front() << " vs " << e.xmin;
    EXPECT_TRUE(same_to_6_digits(s.x.back(), e.xmax)) << s.x.back() << " vs " << e.xmax;
    EXPECT_LT(s.x.front(), s.x.back());   // ascending, as the README says
    EXPECT_FALSE(s.meta.sample.empty());  // "# substance: ..."
  }
  std::size_t files = 0;
  for (const auto& f : fs::directory_iterator(raman_ / "xy")) {
    ++files;
    EXPECT_TRUE(listed.count("xy/" + f.path().filename().string())) << f.path();
  }
  EXPECT_EQ(files, 31u);
}

TEST_F(SharedData, EveryOriginalHasTheManifestPointCountAndExactRange) {
  for (const Entry& e : manifest_) {
    SCOPED_TRACE(e.orig);
    const Spectrum s = read_ok(raman_ / e.orig);
    ASSERT_EQ(s.size(), e.n);
    EXPECT_EQ(s.x_unit, XUnit::raman_shift_cm1);
    EXPECT_DOUBLE_EQ(s.x.front(), e.xmin);
    EXPECT_DOUBLE_EQ(s.x.back(), e.xmax);
  }
}

TEST_F(SharedData, EveryOriginalGivesTheXAndYOfItsXyFile) {
  for (const Entry& e : manifest_) {
    SCOPED_TRACE(e.orig);
    const Spectrum o = read_ok(raman_ / e.orig);
    const Spectrum d = read_ok(raman_ / e.xy);
    ASSERT_EQ(o.size(), d.size());
    std::size_t bad = 0;
    for (std::size_t i = 0; i < o.size(); ++i) {
      if (same_to_6_digits(d.x[i], o.x[i]) && same_to_6_digits(d.y[i], o.y[i])) continue;
      if (++bad <= 3)
        ADD_FAILURE() << "point " << i << ": orig (" << o.x[i] << ", " << o.y[i] << ") xy (" << d.x[i] << ", " << d.y[i]
                      << ")";
    }
    EXPECT_EQ(bad, 0u);
  }
}

TEST_F(SharedData, EveryOriginalFileLoadsAndIsRecognised) {
  std::set<std::string> listed;
  for (const Entry& e : manifest_) listed.insert(e.orig);
  const std::map<std::string, std::string> expected_flavour = {
      {"rruff", "rruff"}, {"enlighten", "enlighten"}, {"ICV", "bwtek"}, {"FMNT", "tsv"},
      {"TOP", "tsv"},     {"LS4", "jasco"},           {"rameau", "tsv"}};
  std::size_t files = 0;
  for (const auto& f : fs::recursive_directory_iterator(raman_ / "orig")) {
    if (!f.is_regular_file() || f.path().extension() == ".json") continue;  // the ASTM peak table
    ++files;
    const std::string rel = fs::relative(f.path(), raman_).string();
    SCOPED_TRACE(rel);
    EXPECT_TRUE(listed.count(rel));
    EXPECT_GE(read_ok(f.path()).size(), 2u);
    std::string want;
    for (const auto& [part, flavour] : expected_flavour)
      if (rel.find(part) != std::string::npos) want = flavour;
    EXPECT_EQ(flavour_of(f.path()), want);
  }
  EXPECT_EQ(files, 31u);
}

TEST_F(SharedData, RruffHeaderBecomesMetadata) {
  const Spectrum s = read_ok(raman_ / manifest_.front().orig);  // calcite
  EXPECT_EQ(s.meta.sample, "Calcite");
  EXPECT_EQ(s.meta.extra.at("RRUFFID"), "R050048");
  EXPECT_EQ(s.meta.extra.at("URL"), "rruff.info/R050048");
}

TEST_F(SharedData, JascoExportBecomesMetadata) {
  const Spectrum s = read_ok(raman_ / "orig/rampy/LS4.txt");
  EXPECT_EQ(s.y_label, "INTENSITY");
  EXPECT_EQ(s.meta.instrument_model, "NRS-3100");
  EXPECT_EQ(s.meta.instrument_serial, "B008561032");
  EXPECT_EQ(s.meta.excitation_nm, 490.20);
  EXPECT_EQ(s.meta.laser_power_mw, 45.5);
  EXPECT_EQ(s.meta.integration_time->count(), 300000.0);
  EXPECT_EQ(s.meta.accumulations, 3);
  EXPECT_EQ(s.meta.detector_temperature_c, -69.0);
  EXPECT_EQ(s.meta.timestamp_utc, "2014-01-10T17:38:47");
  EXPECT_EQ(s.meta.extra.at("Grating"), "2400 l/mm");
}

}  // namespace
}  // namespace ramanbench::spectra
