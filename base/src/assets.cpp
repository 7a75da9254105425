// The asset resolver (docs/files.md, "Where the assets are").
#include "ramanbench/base/assets.hpp"

#include <cstdlib>
#include <system_error>

namespace ramanbench::base {
namespace {

namespace fs = std::filesystem;

// An assets folder holds at least the device profiles and the scenarios.
bool looks_like_assets(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "devices", ec) && fs::is_directory(dir / "scenarios", ec);
}

fs::path running_binary() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : exe;
}

}  // namespace

fs::path resolve_assets_dir(const fs::path& override_dir, const fs::path& exe, const fs::path& source_assets) {
  std::error_code ec;
  if (!override_dir.empty()) return fs::absolute(override_dir, ec).lexically_normal();
  const fs::path installed =
      exe.empty() ? fs::path{} : (exe.parent_path().parent_path() / "share" / "ramanbench").lexically_normal();
  if (!installed.empty() && looks_like_assets(installed)) return installed;
  if (!source_assets.empty() && looks_like_assets(source_assets)) return source_assets;
  return installed.empty() ? source_assets : installed;
}

const fs::path& assets_dir() {
  static const fs::path dir = [] {
    const char* env = std::getenv(k_assets_env);
    return resolve_assets_dir(env != nullptr ? fs::path(env) : fs::path{}, running_binary(),
                              RAMANBENCH_SOURCE_ASSETS_DIR);
  }();
  return dir;
}

}  // namespace ramanbench::base
