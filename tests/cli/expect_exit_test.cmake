# expect_exit_test(NAME EXE LABEL TIMEOUT_S EXIT [COMMAND args...] [STDOUT re] [STDERR re]
#                  [MAX_LINES n] [SETUP fixture] [REQUIRES fixture]): one ctest that runs EXE with
# the arguments through expect_exit.cmake and checks the exit code and output. Shared by the
# command-line test folders.
function(expect_exit_test name exe label timeout exit)
  cmake_parse_arguments(ARG "" "STDOUT;STDERR;MAX_LINES;SETUP;REQUIRES" "COMMAND" ${ARGN})
  set(_args -DEXIT=${exit})
  if(DEFINED ARG_STDOUT)
    list(APPEND _args "-DSTDOUT_MATCH=${ARG_STDOUT}")
  endif()
  if(DEFINED ARG_STDERR)
    list(APPEND _args "-DSTDERR_MATCH=${ARG_STDERR}")
  endif()
  if(DEFINED ARG_MAX_LINES)
    list(APPEND _args -DSTDERR_MAX_LINES=${ARG_MAX_LINES})
  endif()
  string(REPLACE ";" "|" _cmd "${exe};${ARG_COMMAND}")
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${_cmd}" ${_args}
           -P ${CMAKE_SOURCE_DIR}/tests/cli/expect_exit.cmake)
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout})
  if(DEFINED ARG_SETUP)
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${ARG_SETUP})
  endif()
  if(DEFINED ARG_REQUIRES)
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${ARG_REQUIRES})
  endif()
endfunction()
