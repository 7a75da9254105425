// find_peaks against scipy 1.10.1 on every reference spectrum: same kwargs, same searched
// signal, identical indices and bases, floats equal to the last bit (1e-12 relative allowed,
// reported when not exact).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "ramanbench/spectra/peaks.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> reference_files(const fs::path& shared) {
  std::vector<fs::path> files;
  const fs::path dir = shared / "data" / "raman" / "reference";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A kwarg as scipy reads it: a number is the lower bound, a pair is (min, max) with null open.
Interval interval_of(const nlohmann::json& j) {
  if (j.is_array()) {
    Interval iv;
    if (!j.at(0).is_null()) iv.min = j.at(0).get<double>();
    if (!j.at(1).is_null()) iv.max = j.at(1).get<double>();
    return iv;
  }
  return Interval::at_least(j.get<double>());
}

FindPeaksOptions options_of(const nlohmann::json& kw) {
  FindPeaksOptions o;
  for (const auto& [key, v] : kw.items()) {
    if (v.is_null()) continue;
    if (key == "height")
      o.height = interval_of(v);
    else if (key == "threshold")
      o.threshold = interval_of(v);
    else if (key == "distance")
      o.distance = v.get<double>();
    else if (key == "prominence")
      o.prominence = interval_of(v);
    else if (key == "width")
      o.width = interval_of(v);
    else if (key == "wlen")
      o.wlen = v.get<double>();
    else if (key == "rel_height")
      o.rel_height = v.get<double>();
    else if (key == "plateau_size")
      o.plateau_size = interval_of(v);
    else
      ADD_FAILURE() << "unknown find_peaks kwarg " << key;
  }
  return o;
}

struct Deviation {
  double worst_relative = 0;
  std::size_t inexact = 0;
};

void expect_floats(const std::string& what, const std::vector<double>& got, const nlohmann::json& want,
                   Deviation& dev) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const double w = want[i].get<double>();
    if (got[i] == w) continue;
    ++dev.inexact;
    const double rel = std::abs(got[i] - w) / std::max(std::abs(w), 1e-300);
    dev.worst_relative = std::max(dev.worst_relative, rel);
    EXPECT_LE(rel, 1e-12) << what << "[" << i << "]: " << got[i] << " vs scipy " << w;
  }
}

void expect_indices(const std::string& what, const std::vector<std::size_t>& got, const nlohmann::json& want) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], want[i].get<std::size_t>()) << what << "[" << i << "]";
}

}  // namespace

TEST(PeakConformance, AllReferenceSpectraMatchScipy) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto files = reference_files(shared);
  if (files.empty()) RAMANBENCH_MISSING("reference JSON under " << shared);
  EXPECT_EQ(files.size(), 31u);

  Deviation dev;
  std::size_t matched = 0;
  std::size_t total_peaks = 0;
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    std::ifstream in(file);
    const nlohmann::json ref = nlohmann::json::parse(in);
    const auto signal = ref.at("searched_signal").get<std::vector<double>>();
    const auto& peaks = ref.at("peaks");
    const auto table = find_peaks(signal, options_of(peaks.at("find_peaks_kwargs")));
    ASSERT_TRUE(table) << table.error().what();

    const std::size_t failures_before =
        static_cast<std::size_t>(::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count());
    expect_indices("index", table->peaks, peaks.at("index"));
    ASSERT_TRUE(table->prominences && table->widths);
    expect_indices("left_bases", *table->left_bases, peaks.at("left_bases"));
    expect_indices("right_bases", *table->right_bases, peaks.at("right_bases"));
    expect_floats("prominences", *table->prominences, peaks.at("prominences"), dev);
    expect_floats("widths", *table->widths, peaks.at("widths"), dev);
    expect_floats("width_heights", *table->width_heights, peaks.at("width_heights"), dev);
    expect_floats("left_ips", *table->left_ips, peaks.at("left_ips"), dev);
    expect_floats("right_ips", *table->right_ips, peaks.at("right_ips"), dev);
    // `value` is the signal at each peak as the reference wrote it.
    ASSERT_EQ(table->peaks.size(), peaks.at("value").size());
    for (std::size_t i = 0; i < table->peaks.size(); ++i)
      EXPECT_EQ(signal[table->peaks[i]], peaks.at("value")[i].get<double>());

    const std::size_t failures_after =
        static_cast<std::size_t>(::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count());
    if (failures_after == failures_before) ++matched;
    total_peaks += table->peaks.size();
  }
  std::cout << "[conformance] " << matched << "/" << files.size() << " spectra identical to scipy, " << total_peaks
            << " peaks, " << dev.inexact << " floats not bit-equal, worst relative deviation " << dev.worst_relative
            << "\n";
}
