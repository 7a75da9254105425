# ramanbench::base — what every module uses and none should own: errors as values
# (Error, Result), text and line helpers, order statistics, the crash-safe file writer, the
# checked TOML table and where the binary finds its assets. It depends on no other module.
ramanbench_module(base
  PUBLIC tl::expected fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus)
# The source tree's assets/: the last place the resolver looks (a binary run from its build tree).
target_compile_definitions(ramanbench_base PRIVATE RAMANBENCH_SOURCE_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")
