// Helpers shared by the test executables: where the real data live, scratch folders.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ramanbench::test {

// CI=true (or 1) in the environment: what CI and ./setup.sh test set.
bool in_ci();

// ../shared beside the checkout (RAMANBENCH_SHARED_DIR, set by ctest), if it exists.
std::optional<std::filesystem::path> shared_dir();

// tests/data in the source tree (the data the project ships for its tests).
std::filesystem::path test_data_dir();

// The assets folder (standards, scenarios, profiles) as the binary finds it: base::assets_dir(),
// which for a test binary in the build tree is the source tree's assets/.
std::filesystem::path source_assets_dir();

// Two numeric columns of a text file ('#' lines are comments; every other line holds "x y"),
// read without the project's own file readers; nullopt when the file cannot be opened.
struct Xy {
  std::vector<double> x, y;
};
std::optional<Xy> read_xy(const std::filesystem::path& path);

// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace ramanbench::test

// A test that cannot run for want of a tool, a device emulation or ../shared skips with the
// reason outside CI and fails under CI=true, naming what is missing (docs/testing.md): CI can
// never pass by skipping. `what` is streamed, so it may be `"x" << y`.
#define RAMANBENCH_MISSING(what)                       \
  do {                                                 \
    if (::ramanbench::test::in_ci()) {                 \
      GTEST_FAIL() << "CI=true and missing: " << what; \
    } else {                                           \
      GTEST_SKIP() << "missing: " << what;             \
    }                                                  \
  } while (0)

// ../shared as var, or the test skips (fails in CI) when it is not there (a clone without it).
#define RAMANBENCH_REQUIRE_SHARED(var)                                         \
  const auto var##_opt = ::ramanbench::test::shared_dir();                     \
  if (!var##_opt) RAMANBENCH_MISSING("../shared (set RAMANBENCH_SHARED_DIR)"); \
  const std::filesystem::path var = *var##_opt
