# Camera spectrometer tests (ctest label `camera`): the simulated camera behind the FrameSource
# seam, frames written to a temporary folder and read back through cv::VideoCapture's image
# sequence path, the calibration file, the lamp and polystyrene checks, and the command line.
foreach(_t camera_band_test camera_file_test camera_pipeline_test)
  add_executable(ramanbench_${_t} ${_t}.cpp)
  target_include_directories(ramanbench_${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(ramanbench_${_t} PRIVATE ramanbench_instruments_internals ramanbench_options ramanbench_test_support
                        GTest::gtest GTest::gtest_main)
  gtest_discover_tests(ramanbench_${_t} TEST_PREFIX "camera." PROPERTIES LABELS "camera;instruments" TIMEOUT 300
                       DISCOVERY_TIMEOUT 60)
endforeach()

# Frames for the command-line tests, rendered at test time (fixture) and read back by the CLI.
add_executable(ramanbench-camera-frames camera_frames_main.cpp)
target_link_libraries(ramanbench-camera-frames PRIVATE ramanbench_instruments_internals ramanbench_options)

if(NOT TARGET ramanbench)
  return()
endif()
set(_frames ${CMAKE_CURRENT_BINARY_DIR}/frames)
add_test(NAME camera.cli.frames COMMAND ramanbench-camera-frames ${_frames} 4)
set_tests_properties(camera.cli.frames PROPERTIES LABELS "camera;cli" FIXTURES_SETUP camera_frames TIMEOUT 120)

include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
function(camera_cli name exit)
  cmake_parse_arguments(A "" "STDOUT;STDERR" "ARGS" ${ARGN})
  set(_checks)
  if(A_STDOUT)
    list(APPEND _checks STDOUT "${A_STDOUT}")
  endif()
  if(A_STDERR)
    list(APPEND _checks STDERR "${A_STDERR}" MAX_LINES 1)
  endif()
  expect_exit_test(camera.cli.${name} $<TARGET_FILE:ramanbench> "camera;cli" 120 ${exit} COMMAND ${A_ARGS} ${_checks}
                   REQUIRES camera_frames)
endfunction()

set(_seq "camera-file://${_frames}/raman_%03d.png?calibration=${_frames}/camera.toml")
camera_cli(devices 0 ARGS devices STDOUT "cameras \\(V4L2\\):\n  ")
camera_cli(info 0 ARGS spectrometer --uri ${_seq} info STDOUT "pixels: 1280.*c0=792")
camera_cli(acquire.file 0 ARGS spectrometer --uri ${_seq} acquire --integration-ms 20 --averages 3 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_file.json
           STDOUT "1280 pixels, 20.000 ms x 3, .* 0 saturated")
camera_cli(acquire.sim 0 ARGS spectrometer --uri "sim:camera?sample=polystyrene&laser=785:100" acquire --integration-ms 20
           --count 2 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_sim.csv STDOUT "sim-camera: 1280 pixels")
camera_cli(calibrate 0 ARGS calibrate-camera --uri "camera-file://${_frames}/neon_%03d.png?calibration=${_frames}/camera-rough.toml"
           --out ${CMAKE_CURRENT_BINARY_DIR}/fitted.toml --spectrum ${CMAKE_CURRENT_BINARY_DIR}/neon_band.csv
           STDOUT "minus the stored dark: .* lines fitted .* RMS 0\\.0[0-4]")
camera_cli(missing_pattern 1 ARGS spectrometer --uri "camera-file://${_frames}/nothing_%03d.png?calibration=${_frames}/camera.toml" info
           STDERR "no file matches the pattern")
camera_cli(missing_calibration 1 ARGS spectrometer --uri "camera-file://${_frames}/raman_%03d.png?calibration=${_frames}/nope.toml" info
           STDERR "nope.toml")
camera_cli(no_device 1 ARGS spectrometer --uri "camera:///dev/video99?calibration=${_frames}/camera.toml" info
           STDERR "camera '/dev/video99': cannot open")
camera_cli(bad_key 1 ARGS spectrometer --uri "sim:camera?sampel=polystyrene" info STDERR "unknown key 'sampel'")
