# Series files read by a third-party HDF5 reader: h5py (Debian python3-h5py) opens what the
# series writer wrote, and what a SIGKILLed recorder left, and compares every value with the
# frames written. Without python3 and h5py the tests are not registered.
add_executable(ramanbench_series_tool series_tool.cpp)
target_include_directories(ramanbench_series_tool PRIVATE ${CMAKE_SOURCE_DIR}/app/core/test)
target_link_libraries(ramanbench_series_tool PRIVATE ramanbench::core ramanbench_options)

if(NOT RAMANBENCH_PYTHON3)
  return()
endif()
execute_process(COMMAND ${RAMANBENCH_PYTHON3} -c "import h5py, numpy" RESULT_VARIABLE _h5py_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _h5py_rc EQUAL 0)
  ramanbench_missing_test_tool("h5py importable by ${RAMANBENCH_PYTHON3}" "python3-h5py" "h5py series tests")
  return()
endif()

foreach(_case roundtrip killed resumed)
  add_test(NAME series_h5py_${_case}
    COMMAND ${RAMANBENCH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_h5py.py
            --tool $<TARGET_FILE:ramanbench_series_tool> --work ${CMAKE_CURRENT_BINARY_DIR}/work_${_case} ${_case})
  set_tests_properties(series_h5py_${_case} PROPERTIES LABELS "series;interop" TIMEOUT 300)
endforeach()
