# Runs a command and checks its exit code (EXIT), that stdout/stderr/both match the regular
# expressions STDOUT_MATCH / STDERR_MATCH / OUTPUT_MATCH when given, and that stderr has at most
# STDERR_MAX_LINES lines when given (usage errors are one line). The command is CMD, its
# arguments joined by '|' because a ';' inside one add_test argument does not
# reach a -P script intact. Shared by every command-line test folder; ctest's own
# PASS_REGULAR_EXPRESSION is never used, because it ignores the exit code (a sanitizer report at
# exit would pass).
string(REPLACE "|" ";" command "${CMD}")
execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "${EXIT}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXIT}\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED STDOUT_MATCH AND NOT out MATCHES "${STDOUT_MATCH}")
  message(FATAL_ERROR "stdout does not match '${STDOUT_MATCH}':\n${out}")
endif()
if(DEFINED OUTPUT_MATCH AND NOT "${out}${err}" MATCHES "${OUTPUT_MATCH}")
  message(FATAL_ERROR "output does not match '${OUTPUT_MATCH}':\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED STDERR_MATCH AND NOT err MATCHES "${STDERR_MATCH}")
  message(FATAL_ERROR "stderr does not match '${STDERR_MATCH}':\n${err}")
endif()
if(DEFINED STDERR_MAX_LINES)
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines n)
  if(n GREATER STDERR_MAX_LINES)
    message(FATAL_ERROR "stderr has ${n} lines, at most ${STDERR_MAX_LINES} expected:\n${err}")
  endif()
endif()
