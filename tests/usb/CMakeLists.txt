# End-to-end USB tests (ctest label `usb`): the real libusb against simulated spectrometers
# served by umockdev's in-process programmable device. Built only where libumockdev-dev and
# umockdev-wrapper exist; the test binary exits 77 (skipped) outside the preload.
# The command line against simulated spectrometers (no umockdev needed).
if(TARGET ramanbench)
  foreach(_case "usb2000plus?sample=polystyrene;csv" "usb4000?sample=silicon;json" "wasatch-785?sample=cyclohexane;jdx")
    list(GET _case 0 _uri)
    list(GET _case 1 _ext)
    string(REGEX REPLACE "[?].*" "" _name "${_uri}")
    set(_extra "")
    if(_name STREQUAL "wasatch-785")
      set(_extra --laser-mw 100)
    endif()
    add_test(NAME usb.cli.acquire.${_name}
             COMMAND ramanbench spectrometer --uri "sim:${_uri}" acquire --integration-ms 5 --count 2 ${_extra}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/cli_${_name}.${_ext})
    set_tests_properties(usb.cli.acquire.${_name} PROPERTIES LABELS "usb;cli" TIMEOUT 60)
  endforeach()
  include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
  expect_exit_test(usb.cli.info $<TARGET_FILE:ramanbench> "usb;cli" 60 0 COMMAND spectrometer --uri sim:wasatch-785 info
                   STDOUT "pixels: 1024.*c0=772.25")
  expect_exit_test(usb.cli.devices $<TARGET_FILE:ramanbench> "usb;cli" 60 0 COMMAND devices
                   STDOUT "known USB spectrometers: 2457:101e")
  # EEPROM dumps in the vendors' layouts (tests/data/protocol/transcribe.py): the simulator
  # becomes that unit; the cooled Wasatch (TEC 10..20 degC) connects and acquires.
  set(_protocol ${CMAKE_SOURCE_DIR}/tests/data/protocol)
  add_test(NAME usb.cli.eeprom.wasatch_cooled
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ramanbench> -DURI=sim:wasatch-785
                   -DDUMP=${_protocol}/wasatch_wp785_cooled.eeprom -DOUT=${CMAKE_CURRENT_BINARY_DIR}/eeprom_wasatch
                   "-DEXPECT=\"model\": \"WP-785\"|\"serial\": \"WP-00887\"|\"pixels\": 1024|\"tec_min_degC\": 10.0|\"tec_max_degC\": 20.0|\"excitation_nm\": 785.0|\"integration_min_ms\": 3.0|\"integration_max_ms\": 60000.0|772.25,"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_eeprom_dump.cmake)
  add_test(NAME usb.cli.eeprom.ocean_unit
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ramanbench> -DURI=sim:usb2000plus
                   -DDUMP=${_protocol}/ocean_usb2000plus_unit.eeprom -DOUT=${CMAKE_CURRENT_BINARY_DIR}/eeprom_ocean
                   "-DEXPECT=\"model\": \"USB2000+\"|\"serial\": \"USB2+H12345\"|\"pixels\": 2048|\"saturation_counts\": 60000.0|785.513,|1.2e-11\n"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_eeprom_dump.cmake)
  set_tests_properties(usb.cli.eeprom.wasatch_cooled usb.cli.eeprom.ocean_unit PROPERTIES LABELS "usb;cli" TIMEOUT 60)
  expect_exit_test(usb.cli.eeprom.bad_size $<TARGET_FILE:ramanbench> "usb;cli" 60 1
                   COMMAND spectrometer --uri "sim:usb4000?eeprom=${_protocol}/wasatch_wp785_cooled.eeprom" info
                   MAX_LINES 1 STDERR "wasatch_wp785_cooled.eeprom: an Ocean EEPROM dump is 340 bytes")
endif()

if(NOT UMOCKDEV_FOUND OR NOT UMOCKDEV_WRAPPER)
  # cmake/Dependencies.cmake said so (an error under CI=true)
  return()
endif()

add_library(ramanbench_usb_mock STATIC usb_mock.cpp)
target_include_directories(ramanbench_usb_mock PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ramanbench_usb_mock PUBLIC ramanbench_instruments_internals PkgConfig::UMOCKDEV PRIVATE ramanbench_options)

add_executable(ramanbench_usb_e2e_test usb_e2e_test.cpp)
target_compile_definitions(ramanbench_usb_e2e_test PRIVATE RAMANBENCH_USB_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(ramanbench_usb_e2e_test PRIVATE ramanbench_usb_mock ramanbench_options GTest::gtest)

# ASan must come first in the process; umockdev's preload would come first, so relax the check.
set(_usb_env "ASAN_OPTIONS=verify_asan_link_order=0" "UBSAN_OPTIONS=print_stacktrace=1")
add_test(NAME usb.e2e COMMAND ${UMOCKDEV_WRAPPER} $<TARGET_FILE:ramanbench_usb_e2e_test>)
set_tests_properties(usb.e2e PROPERTIES LABELS usb SKIP_RETURN_CODE 77 TIMEOUT 120 ENVIRONMENT "${_usb_env}")

# Acquisition rate through the real libusb path (not part of ramanbench-bench, which has no
# umockdev preload): ramanbench-usb-bench [--benchmark_filter=...], run via umockdev-wrapper.
add_executable(ramanbench-usb-bench usb_libusb_bench.cpp)
target_link_libraries(ramanbench-usb-bench PRIVATE ramanbench_usb_mock ramanbench_options benchmark::benchmark)
set_target_properties(ramanbench-usb-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_test(NAME usb.bench.smoke COMMAND ${UMOCKDEV_WRAPPER} $<TARGET_FILE:ramanbench-usb-bench> --benchmark_min_time=0.05)
set_tests_properties(usb.bench.smoke PROPERTIES LABELS "usb;bench" SKIP_RETURN_CODE 77 TIMEOUT 120 ENVIRONMENT "${_usb_env}")
