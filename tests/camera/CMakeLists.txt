# Camera spectrometer tests (ctest label `camera`): the simulated camera behind the FrameSource
# seam, frames written to a temporary folder and read back through cv::VideoCapture's image
# sequence path, the calibration file, the lamp and polystyrene checks, and the command line.
if(NOT TARGET ramanbench_instruments)
  return()
endif()

foreach(_t camera_band_test camera_file_test camera_pipeline_test)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_t}.cpp)
    continue()
  endif()
  add_executable(ramanbench_${_t} ${_t}.cpp)
  target_include_directories(ramanbench_${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(ramanbench_${_t} PRIVATE RAMANBENCH_TEST_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")
  target_link_libraries(ramanbench_${_t} PRIVATE ramanbench::instruments ramanbench_options ramanbench_test_support
                        GTest::gtest GTest::gtest_main)
  gtest_discover_tests(ramanbench_${_t} TEST_PREFIX "camera." PROPERTIES LABELS "camera;instruments" TIMEOUT 300
                       DISCOVERY_TIMEOUT 60)
endforeach()
