# ramanbench::calibration — the atom-interferometer sensor model, the cascaded EKF, R.json and
# the INS/GNSS reference (README.md, docs/calibration.md). Computation only, over base.
ramanbench_module(calibration PUBLIC ramanbench::base Eigen3::Eigen TEST_DEPS nlohmann_json::nlohmann_json
                  PRIVATE tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json ZLIB::ZLIB)
