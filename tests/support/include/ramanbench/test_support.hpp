// Helpers shared by the test executables: where the real data live, scratch folders.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace ramanbench::test {

// ../shared beside the checkout (RAMANBENCH_SHARED_DIR, set by ctest), if it exists.
std::optional<std::filesystem::path> shared_dir();

// tests/data in the source tree (the data the project ships for its tests).
std::filesystem::path test_data_dir();

// assets/ in the source tree (standards, scenarios, profiles), found from tests/data so that
// it does not depend on how the compiler spelt __FILE__.
std::filesystem::path source_assets_dir();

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

// Skips the current test when ../shared is not there (a clone without it).
#define RAMANBENCH_REQUIRE_SHARED(var)                                      \
  const auto var##_opt = ::ramanbench::test::shared_dir();                 \
  if (!var##_opt) GTEST_SKIP() << "../shared not found (RAMANBENCH_SHARED_DIR)"; \
  const std::filesystem::path var = *var##_opt
