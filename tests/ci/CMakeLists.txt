# The CI gate's own tests (label ci): RAMANBENCH_MISSING fails under CI=true and skips with its
# reason outside CI. tests/ci/check_ctest_run.py is the gate ./setup.sh test runs after ctest.
add_executable(ramanbench_missing_probe_test missing_probe_test.cpp)
target_link_libraries(ramanbench_missing_probe_test PRIVATE ramanbench_test_support ramanbench_options
                      GTest::gtest GTest::gtest_main)
include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
expect_exit_test(ci.missing_fails_in_ci $<TARGET_FILE:ramanbench_missing_probe_test> ci 60 1
                 OUTPUT "CI=true and missing: the probe tool \\(Debian package ramanbench-probe\\)")
set_tests_properties(ci.missing_fails_in_ci PROPERTIES ENVIRONMENT "CI=true")
expect_exit_test(ci.missing_skips_outside_ci $<TARGET_FILE:ramanbench_missing_probe_test> ci 60 0
                 OUTPUT "missing: the probe tool .*\\[  SKIPPED \\] MissingProbe.ToolThatIsNotThere")
set_tests_properties(ci.missing_skips_outside_ci PROPERTIES ENVIRONMENT "CI=false")
# Code and docs cite the project's own docs/ by heading, never the design inputs outside it.
add_test(NAME ci.doc_citations COMMAND ${RAMANBENCH_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/ci/check_doc_citations.py ${CMAKE_SOURCE_DIR})
set_tests_properties(ci.doc_citations PROPERTIES LABELS ci)
# One formatting standard: the tree is what clang-format-14 makes of it (.clang-format).
if(RAMANBENCH_CLANG_FORMAT)
  add_test(NAME ci.format COMMAND ${RAMANBENCH_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/ci/check_format.py
                                  ${RAMANBENCH_CLANG_FORMAT} ${CMAKE_SOURCE_DIR})
  set_tests_properties(ci.format PROPERTIES LABELS ci)
endif()
