# Every third-party dependency of RamanBench is found here, and only here.
# All of them are Debian 12 packages (see setup.sh for the package names);
# nothing is downloaded at build time and no third-party source lives in the tree.

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# Numerics and data formats
find_package(Eigen3 3.4 REQUIRED NO_MODULE)            # libeigen3-dev
find_package(nlohmann_json 3.10 REQUIRED)              # nlohmann-json3-dev
find_package(tomlplusplus 3 REQUIRED)                  # libtomlplusplus-dev
find_package(tl-expected 1.0 REQUIRED)                 # libexpected-dev
find_package(fmt REQUIRED)                             # libfmt-dev
find_package(ZLIB REQUIRED)                            # zlib1g-dev (gzip logs of shared/data/ins)
find_package(spdlog REQUIRED)                          # libspdlog-dev
find_package(CLI11 REQUIRED)                           # libcli11-dev
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)  # libopencv-dev
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)  # libhdf5-dev (serial C API: series recorder)

# Device access (only driver sources use these)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)   # libusb-1.0-0-dev
pkg_check_modules(LIBMODBUS REQUIRED IMPORTED_TARGET libmodbus) # libmodbus-dev
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw) # libhidapi-dev

# GUI: Dear ImGui 1.86 ships as one static libimgui.a with its backends compiled in.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)          # libimgui-dev
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)              # libstb-dev
find_package(glfw3 3.3 REQUIRED)                                 # libglfw3-dev
# LEGACY: the binary links libGL.so.1 (libgl1) whichever GLVND -dev packages a machine has, so
# the Debian package's Depends hold everywhere (with GLVND it linked libOpenGL.so.0 where
# libopengl-dev happened to be installed, libGL.so.1 elsewhere).
set(OpenGL_GL_PREFERENCE LEGACY)
find_package(OpenGL REQUIRED)                                    # libgl-dev
add_library(ramanbench_imgui_core INTERFACE)
target_link_libraries(ramanbench_imgui_core INTERFACE PkgConfig::IMGUI PkgConfig::STB)
add_library(ramanbench_imgui_glfw_gl3 INTERFACE)
target_link_libraries(ramanbench_imgui_glfw_gl3 INTERFACE ramanbench_imgui_core glfw OpenGL::GL ${CMAKE_DL_LIBS})

# Tests and benchmarks (docs/testing.md). RAMANBENCH_BUILD_TESTS=AUTO builds them when GoogleTest
# and Google Benchmark are found and says so otherwise (a machine set up only for the demo);
# ON requires them. A missing test tool leaves its tests unregistered with a notice naming the
# package, except under CI=true with tests ON (what ./setup.sh test configures), where it is an
# error: CI can never pass by leaving tests out.
set(RAMANBENCH_STRICT_TESTS OFF)
if(RAMANBENCH_BUILD_TESTS STREQUAL "ON" AND ("$ENV{CI}" STREQUAL "true" OR "$ENV{CI}" STREQUAL "1"))
  set(RAMANBENCH_STRICT_TESTS ON)
endif()

# ramanbench_missing_test_tool(WHAT PACKAGE TESTS): a test tool is not there.
function(ramanbench_missing_test_tool what package tests)
  if(RAMANBENCH_STRICT_TESTS)
    message(FATAL_ERROR "CI=true: ${what} not found (Debian package ${package}); the ${tests} cannot run. "
                        "./setup.sh test installs it.")
  endif()
  message(NOTICE "${what} not found (Debian package ${package}): the ${tests} will not run")
endfunction()

if(RAMANBENCH_BUILD_TESTS)  # AUTO or ON
  find_package(GTest QUIET)                            # libgtest-dev, libgmock-dev
  find_package(benchmark QUIET)                        # libbenchmark-dev
  if(GTest_FOUND AND benchmark_FOUND)
    set(RAMANBENCH_BUILD_TESTS ON)
  elseif(RAMANBENCH_BUILD_TESTS STREQUAL "ON")
    message(FATAL_ERROR "RAMANBENCH_BUILD_TESTS=ON but GoogleTest or Google Benchmark was not found "
                        "(libgtest-dev libgmock-dev libbenchmark-dev; ./setup.sh test installs them)")
  else()
    message(NOTICE "GoogleTest or Google Benchmark not found: tests are off (./setup.sh test installs them)")
    set(RAMANBENCH_BUILD_TESTS OFF)
  endif()
endif()
if(RAMANBENCH_BUILD_TESTS)
  pkg_check_modules(UMOCKDEV IMPORTED_TARGET umockdev-1.0)  # libumockdev-dev (USB/HID tests)
  find_program(UMOCKDEV_WRAPPER umockdev-wrapper)      # umockdev
  if(NOT UMOCKDEV_FOUND OR NOT UMOCKDEV_WRAPPER)
    ramanbench_missing_test_tool("umockdev" "libumockdev-dev umockdev" "USB and HID end-to-end tests")
  endif()
  find_program(NPM_EXECUTABLE npm)                     # interoperability tests (jcampconverter)
  find_program(NODE_EXECUTABLE node)
  if(NOT NPM_EXECUTABLE OR NOT NODE_EXECUTABLE)
    ramanbench_missing_test_tool("node and npm" "nodejs npm" "JCAMP-DX interoperability tests")
  endif()
  find_program(XVFB_RUN xvfb-run)                      # xvfb (GUI render tests)
  if(NOT XVFB_RUN)
    ramanbench_missing_test_tool("xvfb-run" "xvfb xauth" "GUI render tests")
  endif()
  find_program(MBPOLL_EXECUTABLE mbpoll)               # mbpoll (Modbus client the laser tests use)
  if(NOT MBPOLL_EXECUTABLE)
    ramanbench_missing_test_tool("mbpoll" "mbpoll" "laser tests against a third-party Modbus client")
  endif()
  # Debian's python3, whose modules (pymodbus, h5py, numpy) the tests import; never a python3
  # that comes first on PATH from elsewhere.
  find_program(RAMANBENCH_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT RAMANBENCH_PYTHON3)
    ramanbench_missing_test_tool("/usr/bin/python3" "python3" "tests run by Python (pymodbus, h5py, demo checks)")
  endif()
  # The formatter whose output .clang-format describes; a newer clang-format formats differently.
  find_program(RAMANBENCH_CLANG_FORMAT clang-format-14)  # clang-format-14
  if(NOT RAMANBENCH_CLANG_FORMAT)
    ramanbench_missing_test_tool("clang-format-14" "clang-format-14" "formatting check (ci.format)")
  endif()
endif()
