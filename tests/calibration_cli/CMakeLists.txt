# Command-line tests of `simulate-ai` and `calibrate` on the shipped scenarios and trajectory
# (they run the real binary), and a unit test of the calibrate command's plots.

add_executable(ramanbench_calibration_cli_plots_test plots_test.cpp)
target_link_libraries(ramanbench_calibration_cli_plots_test PRIVATE ramanbench_cli ramanbench_test_support
                      ramanbench_options GTest::gtest GTest::gtest_main)
target_compile_definitions(ramanbench_calibration_cli_plots_test PRIVATE RAMANBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(ramanbench_calibration_cli_plots_test PROPERTIES LABELS "calibration;calibration_cli"
                     DISCOVERY_TIMEOUT 60)

set(_assets ${CMAKE_SOURCE_DIR}/assets)
set(_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${_out})
set(_traj ${_assets}/trajectories/drive0708_0-300s.csv)

include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
function(calib_cli_test name exit)
  expect_exit_test(calibration_cli.${name} $<TARGET_FILE:ramanbench> calibration_cli 120 ${exit} ${ARGN})
endfunction()

calib_cli_test(help_simulate 0 COMMAND simulate-ai --help STDOUT "--trajectory")
calib_cli_test(help_calibrate 0 COMMAND calibrate --help STDOUT "--measurements")

# The shipped scenarios on the shipped trajectory: simulate, then calibrate.
foreach(_s butterfly_drive0708 mach_zehnder_drive0708)
  calib_cli_test(simulate_${_s} 0 SETUP m_${_s} STDOUT "60[01] shots"
                 COMMAND simulate-ai --trajectory ${_traj} --scenario ${_assets}/scenarios/${_s}.toml --out ${_out}/${_s}.csv)
  calib_cli_test(calibrate_${_s} 0 REQUIRES m_${_s} STDOUT "status converged"
                 COMMAND calibrate --measurements ${_out}/${_s}.csv --scenario ${_assets}/scenarios/${_s}.toml
                         --out ${_out}/${_s}.json --plots ${_out}/${_s}_plots)
endforeach()
calib_cli_test(simulate_paper_like 0 SETUP m_paper STDOUT "shots"
               COMMAND simulate-ai --trajectory ${_traj} --scenario ${_assets}/scenarios/paper_like_1100nm.toml
                       --out ${_out}/paper.csv)
# An implausible lambda_opt is no usable result: R.json is written, the exit code is 1.
calib_cli_test(calibrate_paper_like 1 REQUIRES m_paper STDOUT "lambda_opt = 1(099\\.9|100\\.0)[0-9]* .*IMPLAUSIBLE"
               MAX_LINES 1 STDERR "paper.csv: lambda_opt IMPLAUSIBLE"
               COMMAND calibrate --measurements ${_out}/paper.csv --scenario ${_assets}/scenarios/paper_like_1100nm.toml
                       --out ${_out}/paper.json)
# Too few shots to converge (1 and 5): status not_converged in R.json, exit 1 (issue 16).
foreach(_n 1 5)
  add_test(NAME calibration_cli.few_shots_${_n}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ramanbench> -DSHOTS=${_out}/butterfly_drive0708.csv -DN=${_n}
                   -DSCENARIO=${_assets}/scenarios/butterfly_drive0708.toml -DOUT=${_out}/few_${_n}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_few_shots.cmake)
  set_tests_properties(calibration_cli.few_shots_${_n} PROPERTIES LABELS calibration_cli TIMEOUT 120
                       FIXTURES_REQUIRED m_butterfly_drive0708)
endforeach()
file(WRITE ${_out}/no_nominal.toml "[sensor]\ngeometry = \"butterfly\"\n")
calib_cli_test(calibrate_without_nominal 1 REQUIRES m_butterfly_drive0708 MAX_LINES 1
               STDERR "no_nominal.toml: no \\[nominal\\] table"
               COMMAND calibrate --measurements ${_out}/butterfly_drive0708.csv --scenario ${_out}/no_nominal.toml
                       --out ${_out}/no_nominal.json)

# Failures: one line naming the file, line or key; a diverging filter exits 1.
calib_cli_test(calibrate_diverges 1 REQUIRES m_butterfly_drive0708 MAX_LINES 1 STDERR "diverged|fringe_ambiguity"
               COMMAND calibrate --measurements ${_out}/butterfly_drive0708.csv --scenario ${_data}/wrong_nominal.toml
                       --out ${_out}/wrong.json)
calib_cli_test(calibrate_geometry_mismatch 1 REQUIRES m_butterfly_drive0708 MAX_LINES 1 STDERR "geometry butterfly"
               COMMAND calibrate --measurements ${_out}/butterfly_drive0708.csv
                       --scenario ${_assets}/scenarios/mach_zehnder_drive0708.toml --out ${_out}/mismatch.json)
calib_cli_test(unknown_key 1 MAX_LINES 1 STDERR "unknown_key.toml:5: \\[sensor\\] colour: unknown key"
               COMMAND simulate-ai --trajectory ${_traj} --scenario ${_data}/unknown_key.toml --out ${_out}/x.csv)
calib_cli_test(impossible_value 1 MAX_LINES 1 STDERR "impossible_value.toml:3: \\[sensor\\] T_s = -0.05"
               COMMAND simulate-ai --trajectory ${_traj} --scenario ${_data}/impossible_value.toml --out ${_out}/x.csv)
calib_cli_test(trajectory_nan 1 MAX_LINES 1 STDERR "bad_nan.csv:4: column 'omega_y'"
               COMMAND simulate-ai --trajectory ${_data}/bad_nan.csv
                       --scenario ${_assets}/scenarios/butterfly_drive0708.toml --out ${_out}/x.csv)
calib_cli_test(missing_trajectory 2 MAX_LINES 1 STDERR "nonexistent"
               COMMAND simulate-ai --trajectory /nonexistent.csv
                       --scenario ${_assets}/scenarios/butterfly_drive0708.toml --out ${_out}/x.csv)
calib_cli_test(missing_option 2 MAX_LINES 1 STDERR "--out"
               COMMAND calibrate --measurements ${_traj} --scenario ${_assets}/scenarios/butterfly_drive0708.toml)
# calibrate never reads [truth]: identical estimates with it present, changed and removed.
if(RAMANBENCH_PYTHON3)
  add_test(NAME calibration_cli.truth_invariance
           COMMAND ${RAMANBENCH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_truth_invariance.py $<TARGET_FILE:ramanbench>
                   ${_out}/butterfly_drive0708.csv ${_assets}/scenarios/butterfly_drive0708.toml ${_out}/truth_invariance)
  set_tests_properties(calibration_cli.truth_invariance PROPERTIES LABELS "calibration;calibration_cli"
                       FIXTURES_REQUIRED m_butterfly_drive0708)
endif()
