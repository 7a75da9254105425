# ramanbench::core — policy and services shared by the CLI and the GUI: charts, the
# processing pipeline as configured by users, writers, sessions and workers.
ramanbench_module(core
  PUBLIC ramanbench::spectra
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
# The laser-safety policy and the laser worker drive a LaserSource (instruments).
if(TARGET ramanbench_instruments)
  target_link_libraries(ramanbench_core PUBLIC ramanbench::instruments)
endif()
# The series recorder writes HDF5 through the serial C API.
target_link_libraries(ramanbench_core PRIVATE PkgConfig::HDF5)
# The GUI's DeviceBench runs the calibration engine (SIL + cascaded EKF) in the background.
target_link_libraries(ramanbench_core PUBLIC ramanbench::calibration)
# Batch plans read one mixed-type key (excitation_nm) straight from toml++.
target_link_libraries(ramanbench_core PRIVATE tomlplusplus::tomlplusplus)
