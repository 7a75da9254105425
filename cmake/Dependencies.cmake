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
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED)                                    # libgl-dev
add_library(ramanbench_imgui_core INTERFACE)
target_link_libraries(ramanbench_imgui_core INTERFACE PkgConfig::IMGUI PkgConfig::STB)
add_library(ramanbench_imgui_glfw_gl3 INTERFACE)
target_link_libraries(ramanbench_imgui_glfw_gl3 INTERFACE ramanbench_imgui_core glfw OpenGL::GL ${CMAKE_DL_LIBS})

# Tests and benchmarks
if(RAMANBENCH_BUILD_TESTS)
  find_package(GTest REQUIRED)                         # libgtest-dev
  find_package(benchmark REQUIRED)                     # libbenchmark-dev
  pkg_check_modules(UMOCKDEV IMPORTED_TARGET umockdev-1.0)  # libumockdev-dev (USB/HID tests)
  find_program(UMOCKDEV_WRAPPER umockdev-wrapper)      # umockdev
  find_program(NPM_EXECUTABLE npm)                     # interoperability tests (jcampconverter)
  find_program(NODE_EXECUTABLE node)
  find_program(XVFB_RUN xvfb-run)                      # xvfb (GUI render tests)
  find_program(H5PY_PYTHON3 python3 HINTS /usr/bin)    # python3-h5py (series files read by h5py)
endif()
