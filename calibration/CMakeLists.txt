# ramanbench::calibration — built once it has sources (see README.md).
file(GLOB _calibration_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(_calibration_src)
  ramanbench_module(calibration PUBLIC ramanbench::spectra Eigen3::Eigen TEST_DEPS nlohmann_json::nlohmann_json
                    PRIVATE tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json ZLIB::ZLIB)
endif()
