# ramanbench::core — policy and services shared by the CLI and the GUI: charts, the
# processing pipeline as configured by users, writers, sessions and workers.
# The laser-safety policy and the workers drive instruments; the GUI's DeviceBench runs the
# calibration engine in the background; the series recorder writes HDF5 through the serial C
# API; batch plans read one mixed-type key (excitation_nm) straight from toml++.
ramanbench_module(core
  PUBLIC ramanbench::spectra ramanbench::instruments ramanbench::calibration
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::HDF5 tomlplusplus::tomlplusplus)
