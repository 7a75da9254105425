# The ramanbench binary: app/core (policy, workers, writers), app/cli (subcommands),
# app/gui and app/platform (operator GUI) over one core.

add_subdirectory(core)
add_subdirectory(gui)
add_subdirectory(platform)

file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM _cli_src ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
add_library(ramanbench_cli STATIC ${_cli_src})
target_include_directories(ramanbench_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ramanbench_cli
  PUBLIC ramanbench::core ramanbench::spectra ramanbench::calibration CLI11::CLI11 spdlog::spdlog
  PRIVATE ramanbench_options ramanbench::platform ramanbench::instruments nlohmann_json::nlohmann_json)

add_executable(ramanbench cli/main.cpp)
target_link_libraries(ramanbench PRIVATE ramanbench_cli ramanbench_options)
set_target_properties(ramanbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
