// Conformance with pybaselines 1.2.1: asls, arpls and airpls with the reference parameters on
// all reference spectra (shared/data/raman/reference/*.json) must give the same number of
// solves, the same converged flag and the baseline within 1e-8 of (max y - min y) at every
// point — for every available backend, single-spectrum and batch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ramanbench/spectra/whittaker.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::spectra;

namespace {

struct Reference {
  int n_iter = 0;
  bool converged = false;
  std::vector<double> baseline;
};

struct RefSpectrum {
  std::string name;
  std::vector<double> y;
  double range = 0;
  std::map<std::string, Reference> methods;
};

const std::vector<RefSpectrum>& reference_spectra(const std::filesystem::path& shared) {
  static std::vector<RefSpectrum> cache;
  if (!cache.empty()) return cache;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(shared / "data/raman/reference")) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    const auto j = nlohmann::json::parse(in);
    RefSpectrum s;
    s.name = f.stem().string();
    s.y = j.at("y").get<std::vector<double>>();
    const auto [lo, hi] = std::minmax_element(s.y.begin(), s.y.end());
    s.range = *hi - *lo;
    for (const char* m : {"asls", "arpls", "airpls"}) {
      const auto& b = j.at("baselines").at(m);
      s.methods[m] = {b.at("n_iter").get<int>(), b.at("converged").get<bool>(),
                      b.at("baseline").get<std::vector<double>>()};
    }
    cache.push_back(std::move(s));
  }
  return cache;
}

std::vector<WhittakerBackend> backends() {
  std::vector<WhittakerBackend> out;
  for (auto b :
       {WhittakerBackend::reference, WhittakerBackend::scalar, WhittakerBackend::avx2, WhittakerBackend::avx512}) {
    if (backend_available(b)) out.push_back(b);
  }
  return out;
}

using SingleFn = std::function<Result<BaselineResult>(std::span<const double>, WhittakerBackend)>;
using BatchFn =
    std::function<Result<std::vector<BaselineResult>>(std::span<const std::span<const double>>, WhittakerBackend)>;

struct Tally {
  int iter_match = 0, conv_match = 0, total = 0;
  double worst = 0;
  std::string worst_name;
};

void check_one(const RefSpectrum& s, const Reference& ref, const BaselineResult& got, const std::string& label,
               Tally& t) {
  ++t.total;
  if (got.iterations == ref.n_iter) ++t.iter_match;
  if (got.converged == ref.converged) ++t.conv_match;
  EXPECT_EQ(got.iterations, ref.n_iter) << label << " " << s.name;
  EXPECT_EQ(got.converged, ref.converged) << label << " " << s.name;
  ASSERT_EQ(got.baseline.size(), ref.baseline.size()) << label << " " << s.name;
  double worst = 0;
  for (std::size_t i = 0; i < got.baseline.size(); ++i)
    worst = std::max(worst, std::abs(got.baseline[i] - ref.baseline[i]));
  worst /= s.range;
  EXPECT_LE(worst, 1e-8) << label << " " << s.name;
  if (worst > t.worst) {
    t.worst = worst;
    t.worst_name = s.name;
  }
}

void report(const std::string& label, const Tally& t) {
  std::printf("%-22s n_iter %d/%d  converged %d/%d  worst |dz|/range %.2e (%s)\n", label.c_str(), t.iter_match, t.total,
              t.conv_match, t.total, t.worst, t.worst_name.c_str());
}

void run_single(const char* method, const SingleFn& fn) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto& spectra = reference_spectra(shared);
  ASSERT_EQ(spectra.size(), 31U);
  for (auto b : backends()) {
    Tally t;
    const std::string label = std::string(method) + "/" + std::string(to_string(b));
    for (const auto& s : spectra) {
      auto got = fn(s.y, b);
      ASSERT_TRUE(got) << got.error().what();
      check_one(s, s.methods.at(method), *got, label, t);
    }
    report(label, t);
  }
}

// Batches group spectra of equal length, as the API requires.
void run_batch(const char* method, const BatchFn& fn) {
  RAMANBENCH_REQUIRE_SHARED(shared);
  const auto& spectra = reference_spectra(shared);
  std::map<std::size_t, std::vector<const RefSpectrum*>> by_length;
  for (const auto& s : spectra) by_length[s.y.size()].push_back(&s);
  for (auto b : backends()) {
    Tally t;
    const std::string label = std::string(method) + "_batch/" + std::string(to_string(b));
    for (const auto& [n, group] : by_length) {
      std::vector<std::span<const double>> ys;
      for (const auto* s : group) ys.emplace_back(s->y);
      auto got = fn(ys, b);
      ASSERT_TRUE(got) << got.error().what();
      ASSERT_EQ(got->size(), group.size());
      for (std::size_t k = 0; k < group.size(); ++k)
        check_one(*group[k], group[k]->methods.at(method), (*got)[k], label, t);
    }
    report(label, t);
  }
}

}  // namespace

TEST(WhittakerConformance, Asls) {
  run_single("asls", [](std::span<const double> y, WhittakerBackend b) {
    AslsParams p;
    p.backend = b;
    return asls(y, p);
  });
}

TEST(WhittakerConformance, Arpls) {
  run_single("arpls", [](std::span<const double> y, WhittakerBackend b) {
    ArplsParams p;
    p.backend = b;
    return arpls(y, p);
  });
}

TEST(WhittakerConformance, Airpls) {
  run_single("airpls", [](std::span<const double> y, WhittakerBackend b) {
    AirplsParams p;
    p.backend = b;
    return airpls(y, p);
  });
}

TEST(WhittakerConformance, AslsBatch) {
  run_batch("asls", [](std::span<const std::span<const double>> ys, WhittakerBackend b) {
    AslsParams p;
    p.backend = b;
    return asls_batch(ys, p);
  });
}

TEST(WhittakerConformance, ArplsBatch) {
  run_batch("arpls", [](std::span<const std::span<const double>> ys, WhittakerBackend b) {
    ArplsParams p;
    p.backend = b;
    return arpls_batch(ys, p);
  });
}

TEST(WhittakerConformance, AirplsBatch) {
  run_batch("airpls", [](std::span<const std::span<const double>> ys, WhittakerBackend b) {
    AirplsParams p;
    p.backend = b;
    return airpls_batch(ys, p);
  });
}
