# GUI tests beyond app/gui's own: the headless driver library every GUI test uses, the
# no-blocking and power-meter panel tests over DeviceBench, the source check on app/gui's includes, and —
# when xvfb-run exists — render tests and the `ramanbench gui` smoke test under Xvfb (labels gui
# and xvfb; app/gui's own headless tests also carry the module label gui, so `-LE xvfb` is the
# way to skip only the Xvfb ones).

add_library(ramanbench_gui_test_driver STATIC headless_driver.cpp)
target_include_directories(ramanbench_gui_test_driver PUBLIC include)
target_link_libraries(ramanbench_gui_test_driver PUBLIC ramanbench::gui ramanbench_imgui_core GTest::gtest
                      PRIVATE ramanbench_options)

add_executable(ramanbench_gui_no_blocking_test no_blocking_test.cpp)
target_link_libraries(ramanbench_gui_no_blocking_test PRIVATE ramanbench_gui_test_driver ramanbench::core
                      ramanbench_test_support ramanbench_options GTest::gtest GTest::gtest_main)
gtest_discover_tests(ramanbench_gui_no_blocking_test PROPERTIES LABELS gui_headless DISCOVERY_TIMEOUT 60)

# The Laser panel's "at sample" line over DeviceBench with a simulated power meter.
add_executable(ramanbench_gui_power_meter_panel_test power_meter_panel_test.cpp)
target_link_libraries(ramanbench_gui_power_meter_panel_test PRIVATE ramanbench_gui_test_driver ramanbench::core
                      ramanbench_test_support ramanbench_options GTest::gtest GTest::gtest_main)
gtest_discover_tests(ramanbench_gui_power_meter_panel_test PROPERTIES LABELS gui_headless DISCOVERY_TIMEOUT 60)

# app/gui must not include driver headers, GLFW or GL (docs/gui.md, "The no-blocking rule").
add_test(NAME gui.source_check
         COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_SOURCE_DIR}/app/gui -P ${CMAKE_CURRENT_SOURCE_DIR}/source_check.cmake)
set_tests_properties(gui.source_check PROPERTIES LABELS gui_headless)

set(_artifacts ${CMAKE_BINARY_DIR}/artifacts)
file(MAKE_DIRECTORY ${_artifacts})
add_executable(ramanbench_gui_render_test render_test.cpp)
target_link_libraries(ramanbench_gui_render_test PRIVATE ramanbench_gui_test_driver ramanbench::platform ramanbench_test_support
                      ramanbench::core ramanbench_options GTest::gtest GTest::gtest_main)
if(XVFB_RUN)  # cmake/Dependencies.cmake says when it is missing (an error under CI=true)
  # xvfb-run -a starts its search for a free display at 99 by default; builds of several
  # worktrees on one machine then race for the same number (a test loses its display
  # mid-run). Each build directory starts its search at its own number instead.
  string(MD5 _build_hash "${CMAKE_BINARY_DIR}")
  string(SUBSTRING "${_build_hash}" 0 4 _build_hash)
  math(EXPR _xvfb_server "0x${_build_hash} % 800 + 100")
  # Mesa's dlopen'ed driver reports ~224 bytes of leaks: only these tests ignore leaks.
  set(_env "LIBGL_ALWAYS_SOFTWARE=1;UI_ARTIFACT_DIR=${_artifacts};ASAN_OPTIONS=detect_leaks=0")
  add_test(NAME gui.render COMMAND ${XVFB_RUN} -a -n ${_xvfb_server} -s "-screen 0 1280x800x24 -noreset" $<TARGET_FILE:ramanbench_gui_render_test>)
  # -noreset: the render test opens a second window after closing the first; an X server that
  # resets when its last client leaves refuses connections for a moment (a flaky "Failed to
  # open display"). RESOURCE_LOCK: two xvfb-run -a started together can pick the same number.
  set_tests_properties(gui.render PROPERTIES LABELS "gui;xvfb" TIMEOUT 120 ENVIRONMENT "${_env}" RESOURCE_LOCK xvfb)
  include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
  expect_exit_test(gui.smoke_sim_screenshot ${XVFB_RUN} "gui;xvfb" 120 0
                   COMMAND -a -n ${_xvfb_server} -s "-screen 0 1280x800x24" $<TARGET_FILE:ramanbench> gui --sim --frames 30
                           --screenshot ${_artifacts}/app.png --settings ${CMAKE_CURRENT_BINARY_DIR}/smoke_settings.json
                   OUTPUT "30 frames in")
  set_tests_properties(gui.smoke_sim_screenshot PROPERTIES ENVIRONMENT "${_env}" RESOURCE_LOCK xvfb)
endif()
add_test(NAME gui.source_check_detects
         COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/fixtures -P ${CMAKE_CURRENT_SOURCE_DIR}/source_check.cmake)
set_tests_properties(gui.source_check_detects PROPERTIES LABELS gui_headless WILL_FAIL TRUE)
