# Compiler settings for the project's own code: warnings (as errors), sanitizers,
# fuzzing instrumentation, and the helpers every module's CMakeLists uses.

add_library(ramanbench_options INTERFACE)
target_compile_options(ramanbench_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(RAMANBENCH_WERROR)
  target_compile_options(ramanbench_options INTERFACE -Werror)
endif()

if(RAMANBENCH_SANITIZE)
  set(_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${_san})
  add_link_options(${_san})
endif()

if(RAMANBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAMANBENCH_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation for all code, so the fuzzers see the libraries' branches; only
  # the fuzz targets themselves link libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

configure_file(${CMAKE_SOURCE_DIR}/cmake/version.hpp.in
               ${CMAKE_BINARY_DIR}/generated/ramanbench/version.hpp @ONLY)

# ramanbench_module(NAME DEPS...) — a library from NAME/src/*.cpp with public headers in
# NAME/include/ramanbench/NAME/, and its unit tests from NAME/test/*_test.cpp.
function(ramanbench_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE;TEST_DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
  add_library(ramanbench_${name} STATIC ${_src})
  add_library(ramanbench::${name} ALIAS ramanbench_${name})
  target_include_directories(ramanbench_${name}
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(ramanbench_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ramanbench_options ${ARG_PRIVATE})
  if(RAMANBENCH_BUILD_TESTS)
    # One test executable per *_test.cpp, so a test file links only what it uses.
    file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
    foreach(_t IN LISTS _tests)
      get_filename_component(_stem ${_t} NAME_WE)
      set(_exe ramanbench_${name}_${_stem})
      add_executable(${_exe} ${_t})
      # A module's unit tests see its internal headers (src/) as well as its public ones.
      target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
      target_link_libraries(${_exe} PRIVATE ramanbench_${name} ramanbench_options
                            ramanbench_test_support ${ARG_TEST_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
      gtest_discover_tests(${_exe}
        WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test
        PROPERTIES LABELS ${name} ENVIRONMENT "RAMANBENCH_SHARED_DIR=${RAMANBENCH_SHARED_DIR}"
        DISCOVERY_TIMEOUT 60)
    endforeach()
  endif()
endfunction()
