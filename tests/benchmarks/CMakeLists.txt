# ramanbench-bench: every benchmark of the project (Google Benchmark), one *_bench.cpp per
# area. Run: build/main/ramanbench-bench [--benchmark_filter=REGEX]
file(GLOB _bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(ramanbench-bench ${_bench_src})
# The series recorder and batch runner benchmarks need the app core; the USB ones a driver.
target_link_libraries(ramanbench-bench PRIVATE ramanbench::spectra ramanbench::calibration ramanbench::core
                      ramanbench_instruments_internals ramanbench_test_support ramanbench_options
                      benchmark::benchmark benchmark::benchmark_main nlohmann_json::nlohmann_json)
set_target_properties(ramanbench-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# A short smoke run under ctest proves every benchmark still runs (and none skips with an
# error); figures come from a full run.
add_test(NAME bench.smoke COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ramanbench-bench>
                                  -DJSON=${CMAKE_CURRENT_BINARY_DIR}/smoke.json -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke.cmake)
set_tests_properties(bench.smoke PROPERTIES LABELS bench TIMEOUT 600
                     ENVIRONMENT "RAMANBENCH_SHARED_DIR=${RAMANBENCH_SHARED_DIR}")
