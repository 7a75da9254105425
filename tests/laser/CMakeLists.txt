# Process-level laser tests: `ramanbench sim laser`, `ramanbench laser`, mbpoll and a pymodbus
# server, each started by the test on 127.0.0.1 (ephemeral ports) and stopped by its own pid.
# pymodbus (the third-party server) in Debian's python3, with the serial modules it imports.
set(_pymodbus_python "")
if(RAMANBENCH_PYTHON3)
  execute_process(COMMAND ${RAMANBENCH_PYTHON3} -c "import pymodbus.server, serial, serial_asyncio"
                  RESULT_VARIABLE _pymodbus_rc OUTPUT_QUIET ERROR_QUIET)
  if(_pymodbus_rc EQUAL 0)
    set(_pymodbus_python ${RAMANBENCH_PYTHON3})
  else()
    ramanbench_missing_test_tool("pymodbus importable by ${RAMANBENCH_PYTHON3}"
                                 "python3-pymodbus python3-serial python3-serial-asyncio" "pymodbus server tests")
  endif()
endif()
add_executable(ramanbench_laser_process_test laser_process_test.cpp laser_process.cpp)
target_link_libraries(ramanbench_laser_process_test PRIVATE ramanbench::instruments ramanbench_options ramanbench_test_support
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(ramanbench_laser_process_test PRIVATE
  RAMANBENCH_BIN="$<TARGET_FILE:ramanbench>"
  MBPOLL_BIN="${MBPOLL_EXECUTABLE}"
  PYTHON3_BIN="${_pymodbus_python}"
  PYMODBUS_SERVER="${CMAKE_CURRENT_SOURCE_DIR}/pymodbus_rbl1_server.py")
add_dependencies(ramanbench_laser_process_test ramanbench)
gtest_discover_tests(ramanbench_laser_process_test PROPERTIES LABELS laser DISCOVERY_TIMEOUT 60)
