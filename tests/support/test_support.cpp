// Test data locations and scratch folders.
#include "ramanbench/test_support.hpp"

#include "ramanbench/base/assets.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <random>
#include <string_view>
#include <unistd.h>

namespace ramanbench::test {

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && (std::string_view(ci) == "true" || std::string_view(ci) == "1");
}

std::optional<std::filesystem::path> shared_dir() {
  const char* env = std::getenv("RAMANBENCH_SHARED_DIR");
  std::filesystem::path p = env ? env : RAMANBENCH_DEFAULT_SHARED_DIR;
  std::error_code ec;
  if (std::filesystem::is_directory(p / "data", ec)) return std::filesystem::weakly_canonical(p, ec);
  return std::nullopt;
}

std::optional<Xy> read_xy(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  Xy xy;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double a = 0, b = 0;
    if (ss >> a >> b) {
      xy.x.push_back(a);
      xy.y.push_back(b);
    }
  }
  return xy;
}

std::filesystem::path test_data_dir() { return RAMANBENCH_TEST_DATA_DIR; }

std::filesystem::path source_assets_dir() { return base::assets_dir(); }

TempDir::TempDir() {
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() /
          ("ramanbench-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace ramanbench::test
