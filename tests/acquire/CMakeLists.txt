# Process-level tests of `ramanbench acquire`: kill -9 at random moments and resume, SIGINT and
# SIGTERM, the interlock opening on `ramanbench sim laser`, a full disk (a small tmpfs, when
# the test may mount one) and an output folder that cannot be created. Each test starts the
# processes it needs and stops them by their own pid.
add_executable(ramanbench_acquire_process_test acquire_process_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../laser/laser_process.cpp)
target_include_directories(ramanbench_acquire_process_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../laser)
target_link_libraries(ramanbench_acquire_process_test PRIVATE ramanbench::core ramanbench::instruments ramanbench_test_support
                      ramanbench_options GTest::gtest GTest::gtest_main)
target_compile_definitions(ramanbench_acquire_process_test PRIVATE RAMANBENCH_BIN="$<TARGET_FILE:ramanbench>")
add_dependencies(ramanbench_acquire_process_test ramanbench)
gtest_discover_tests(ramanbench_acquire_process_test PROPERTIES LABELS acquire DISCOVERY_TIMEOUT 60)
