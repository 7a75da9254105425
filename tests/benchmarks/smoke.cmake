# bench.smoke: runs every benchmark once, briefly, and fails when the executable exits non-zero
# or any benchmark called SkipWithError (Google Benchmark still exits 0 then), naming them.
# -DEXE=ramanbench-bench -DJSON=where the results go
execute_process(COMMAND ${EXE} --benchmark_min_time=0.001 --benchmark_filter=. --benchmark_out=${JSON}
                        --benchmark_out_format=json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ramanbench-bench exited ${rc}\n${out}\n${err}")
endif()
file(READ ${JSON} json)
string(JSON n LENGTH "${json}" benchmarks)
if(n EQUAL 0)
  message(FATAL_ERROR "ramanbench-bench ran no benchmark")
endif()
set(failed "")
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${json}" benchmarks ${i} name)
  string(JSON error ERROR_VARIABLE no_error GET "${json}" benchmarks ${i} error_occurred)
  if(error STREQUAL "ON" OR error STREQUAL "true" OR error STREQUAL "1")
    string(JSON message ERROR_VARIABLE no_message GET "${json}" benchmarks ${i} error_message)
    list(APPEND failed "${name}: ${message}")
  endif()
endforeach()
if(failed)
  string(REPLACE ";" "\n  " failed "${failed}")
  message(FATAL_ERROR "benchmarks that skipped with an error:\n  ${failed}")
endif()
message(STATUS "${n} benchmarks ran, none skipped with an error")
