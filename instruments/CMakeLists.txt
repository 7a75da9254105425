# ramanbench::instruments — device interfaces, drivers and simulators. Only driver sources
# here include <modbus.h>, <libusb.h>, <hidapi.h> or OpenCV capture headers; the libraries
# are linked PRIVATE so nothing above sees them.
ramanbench_module(instruments
  PUBLIC ramanbench::spectra Threads::Threads
  PRIVATE PkgConfig::LIBMODBUS PkgConfig::LIBUSB PkgConfig::HIDAPI tomlplusplus::tomlplusplus util)
# The camera spectrometer (src/camera/): OpenCV capture, codecs and image processing.
target_link_libraries(ramanbench_instruments PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)

# The simulators include no driver header (docs/protocols.md): checked over every simulator
# file and the project headers they include; the fixture proves the check can fail.
if(RAMANBENCH_BUILD_TESTS)
  set(_sims "sim/sim_ocean_unit.cpp|sim/sim_ocean_device.cpp|sim/sim_wasatch_unit.cpp|sim/sim_wasatch_device.cpp|sim/sim_usb_device.cpp|sim/sim_usb_transport.cpp|sim/sim_spectrometer_factory.cpp|power/sim_power_sensor.cpp|sim_spectro_device.hpp|sim_ocean_unit.hpp|sim_wasatch_unit.hpp|power_meter_sim.hpp")
  add_test(NAME instruments.sim_include_check
           COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/include -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/src
                   "-DFILES=${_sims}" -P ${CMAKE_CURRENT_SOURCE_DIR}/test/sim_include_check.cmake)
  set_tests_properties(instruments.sim_include_check PROPERTIES LABELS "instruments;usb;hid")
  include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
  expect_exit_test(instruments.sim_include_check_detects ${CMAKE_COMMAND} instruments 60 1
                   COMMAND -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/include -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/test
                           -DFILES=sim_include_fixture/leaky_sim.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/test/sim_include_check.cmake
                   OUTPUT "leaky_sim_table.hpp includes spectrometer/wasatch_model.hpp")
endif()

# For the tests outside this folder that drive a driver or simulator directly (tests/usb,
# tests/hid, tests/camera, the benchmarks): the internal headers in src/ as well. Nothing in app/
# links it; app/ sees only include/.
add_library(ramanbench_instruments_internals INTERFACE)
target_include_directories(ramanbench_instruments_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ramanbench_instruments_internals INTERFACE ramanbench::instruments)
