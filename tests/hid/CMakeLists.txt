# HID power-meter tests (ctest label `hid`): the command line against the simulated sensor
# (no umockdev needed), and end to end the real hidapi hidraw backend against the simulated
# sensor behind an emulated /dev/hidrawN (umockdev). The e2e binary exits 77 (skipped) outside
# the preload; ctest runs it through umockdev-wrapper, so in CI it runs.
if(TARGET ramanbench)
  include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
  expect_exit_test(hid.cli.read $<TARGET_FILE:ramanbench> "hid;cli" 60 0
                   COMMAND power-meter --uri "sim:power-meter?coupling=0.5&laser=785:40" read --count 3 --poll-hz 20
                   OUTPUT "19\\.99[0-9]* mW \\(13\\.01 dBm\\).*13\\.01 dBm.*13\\.01 dBm")
  expect_exit_test(hid.cli.info $<TARGET_FILE:ramanbench> "hid;cli" 60 0 COMMAND power-meter --uri sim:power-meter info
                   OUTPUT "model: PWR-SEN-6GHS\\+.*profile: optical")
  expect_exit_test(hid.cli.bad_uri $<TARGET_FILE:ramanbench> "hid;cli" 60 1 COMMAND power-meter --uri sim:power-meter?coupling=7 read
                   MAX_LINES 1 STDERR "coupling '7' is not a number")
  expect_exit_test(hid.cli.devices $<TARGET_FILE:ramanbench> "hid;cli" 60 0 COMMAND devices
                   OUTPUT "HID power meters:.*sim:power-meter")
  # Firmware that pads with 0xFF or spaces where the notes have 0 (issue 15), and the trace.
  foreach(_pad ff space)
    expect_exit_test(hid.cli.padding_${_pad} $<TARGET_FILE:ramanbench> "hid;cli" 60 0
                     COMMAND power-meter --uri "sim:power-meter?coupling=0.5&laser=785:40&padding=${_pad}"
                             --usb-trace ${CMAKE_CURRENT_BINARY_DIR}/padding_${_pad}.trace read --count 2 --poll-hz 20
                     OUTPUT "19\\.99[0-9]* mW \\(13\\.01 dBm\\)")
  endforeach()
endif()

if(NOT UMOCKDEV_FOUND OR NOT UMOCKDEV_WRAPPER)
  # cmake/Dependencies.cmake said so (an error under CI=true)
  return()
endif()

add_executable(ramanbench_hid_e2e_test hid_e2e_test.cpp hid_mock.cpp)
target_include_directories(ramanbench_hid_e2e_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ramanbench_hid_e2e_test PRIVATE RAMANBENCH_BINARY="$<TARGET_FILE:ramanbench>")
target_link_libraries(ramanbench_hid_e2e_test PRIVATE ramanbench_instruments_internals PkgConfig::UMOCKDEV ramanbench_options
                      GTest::gtest util)
add_dependencies(ramanbench_hid_e2e_test ramanbench)

# ASan must come first in the process; umockdev's preload would come first, so relax the check.
set(_hid_env "ASAN_OPTIONS=verify_asan_link_order=0" "UBSAN_OPTIONS=print_stacktrace=1")
add_test(NAME hid.e2e COMMAND ${UMOCKDEV_WRAPPER} $<TARGET_FILE:ramanbench_hid_e2e_test>)
set_tests_properties(hid.e2e PROPERTIES LABELS hid SKIP_RETURN_CODE 77 TIMEOUT 180 ENVIRONMENT "${_hid_env}")
