# `ramanbench ins` command-line tests: exit codes, one-line errors and a run on the shipped
# drive 0708 excerpt, through the real binary.
set(_exe $<TARGET_FILE:ramanbench>)

set(_drive ${RAMANBENCH_SHARED_DIR}/data/ins/rtklibexplorer_drive0708)
set(_imu ${_drive}/imu_drive0708_0-300s.txt)
set(_gnss ${_drive}/gnss_drive0708_0-300s.pos)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${_out})
file(WRITE ${_out}/imu_bad.txt "# t wx wy wz fx fy fz\n243261.854 0 0 0 0 0 -9.8\n243261.864 0 0 x 0 0 -9.8\n")
file(WRITE ${_out}/gnss_empty.pos "%  GPST latitude(deg) longitude(deg) height(m) Q ns\n")
file(WRITE ${_out}/scale.cfg "scale_factors = true\n")
file(WRITE ${_out}/bad.cfg "# settings\nimu_time_offset_s = -0.125\nlever = [0, 0, 1]\n")

include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
function(ins_cli_test name exit)
  expect_exit_test(ins_cli.${name} ${_exe} cli 300 ${exit} ${ARGN})
endfunction()

ins_cli_test(help 0 COMMAND ins --help STDOUT "--outage")
ins_cli_test(missing_imu_option 2 COMMAND ins --gnss ${_out}/gnss_empty.pos --out ${_out}/t.csv MAX_LINES 1 STDERR "--imu")
ins_cli_test(missing_imu_file 2 COMMAND ins --imu /nonexistent/imu.txt --gnss ${_out}/gnss_empty.pos --out ${_out}/t.csv
             MAX_LINES 1 STDERR "/nonexistent/imu.txt")
ins_cli_test(bad_imu_line 1 COMMAND ins --imu ${_out}/imu_bad.txt --gnss ${_out}/gnss_empty.pos --out ${_out}/t.csv
             MAX_LINES 1 STDERR "imu_bad.txt:3: expected 7 numbers")
ins_cli_test(empty_gnss 1 COMMAND ins --imu ${_imu} --gnss ${_out}/gnss_empty.pos --out ${_out}/t.csv
             MAX_LINES 1 STDERR "gnss_empty.pos: no GNSS epochs")
ins_cli_test(bad_outage 1 COMMAND ins --imu ${_imu} --gnss ${_gnss} --out ${_out}/t.csv --outage 100
             MAX_LINES 1 STDERR "--outage '100': expected START:DURATION")
ins_cli_test(bad_config 1 COMMAND ins --imu ${_imu} --gnss ${_gnss} --out ${_out}/t.csv --config ${_out}/bad.cfg
             MAX_LINES 1 STDERR "bad.cfg:3: unknown key 'lever'")
if(EXISTS ${_imu})
  ins_cli_test(drive0708 0 COMMAND ins --imu ${_imu} --gnss ${_gnss} --out ${_out}/traj.csv --outage 100:10
               --plots ${_out}/plots
               STDOUT "30000 rows.*outage 100.0:10.0 s: at its end horizontal [0-9.]+ m.*plots ->")
  ins_cli_test(scale_factors 0 COMMAND ins --imu ${_imu} --gnss ${_gnss} --out ${_out}/traj_scale.csv
               --config ${_out}/scale.cfg STDOUT "30000 rows.*21 states: gyro scale \\[.*accelerometer scale")
  # The header that simulate-ai reads.
  add_test(NAME ins_cli.drive0708_header
           COMMAND ${CMAKE_COMMAND} -DFILE=${_out}/traj.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/check_header.cmake)
  set_tests_properties(ins_cli.drive0708_header PROPERTIES DEPENDS ins_cli.drive0708 LABELS cli)
endif()

# The raw logs: the full 549 s drive from the gzipped IMU csv (with its time tags) and .pos;
# corrupt and truncated gzip are covered by calibration/test/ins_raw_reader_test.cpp.
set(_raw ${_drive}/raw)
if(EXISTS ${_raw}/imu_1934.csv.gz)
  ins_cli_test(raw_full 0 COMMAND ins --imu ${_raw}/imu_1934.csv.gz --gnss ${_raw}/gnss_1934_sf.pos.gz
               --out ${_out}/traj_raw.csv --outage 400:10
               STDOUT "raw log, 54860 samples, GPS week 2374, tick stretch \\+25[0-9]\\.[0-9] ppm.*54860 rows.*outage 400.0:10.0 s: at its end horizontal")
  # A gzip without its time-tag file beside it.
  ins_cli_test(raw_no_tag 1 COMMAND ins --imu ${_raw}/gnss_1934_sf.pos.gz --gnss ${_raw}/gnss_1934_sf.pos.gz
               --out ${_out}/x.csv MAX_LINES 1 STDERR "gnss_1934_sf.pos.gz: time-tag file .*gnss_1934_sf.pos.tag.gz not found")
endif()

# The orientation evaluation (docs/calibration.md, "Orientation accuracy") on the shipped data, end to end:
# ins -> simulate-ai -> calibrate -> orientation, for both shipped scenarios.
set(_assets ${CMAKE_SOURCE_DIR}/assets)
if(EXISTS ${_imu})
  ins_cli_test(orient_traj 0 SETUP orient_traj COMMAND ins --imu ${_imu} --gnss ${_gnss} --out ${_out}/orient_traj.csv
               STDOUT "30000 rows")
  foreach(_s butterfly_drive0708 mach_zehnder_drive0708)
    set(_toml ${_assets}/scenarios/${_s}.toml)
    ins_cli_test(orient_sim_${_s} 0 REQUIRES orient_traj SETUP orient_sim_${_s}
                 COMMAND simulate-ai --trajectory ${_out}/orient_traj.csv --scenario ${_toml} --out ${_out}/${_s}_shots.csv
                 STDOUT "shots")
    ins_cli_test(orient_cal_${_s} 0 REQUIRES orient_sim_${_s} SETUP orient_cal_${_s}
                 COMMAND calibrate --measurements ${_out}/${_s}_shots.csv --scenario ${_toml} --out ${_out}/${_s}.json
                 STDOUT "converged")
    string(REPLACE ";" "|" _cmd "${_exe};orientation;--trajectory;${_out}/orient_traj.csv;--scenario;${_toml};--result;${_out}/${_s}.json;--plots;${_out}/orient_${_s};--out;${_out}/orient_${_s}.csv")
    add_test(NAME ins_cli.orientation_${_s}
             COMMAND ${CMAKE_COMMAND} "-DCMD=${_cmd}" -DRESULT=${_out}/${_s}.json -DSERIES=${_out}/orient_${_s}.csv
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_orientation.cmake)
    set_tests_properties(ins_cli.orientation_${_s} PROPERTIES LABELS cli TIMEOUT 300 FIXTURES_REQUIRED orient_cal_${_s})
  endforeach()
  set(_bfly ${_assets}/scenarios/butterfly_drive0708.toml)
  # The reference from the INS (issue 17): the atoms move with the INS solution while the shots
  # carry the car's raw gyro. Its bias (~1e-3 rad/s against the INS's estimate) is 500 times
  # the AI's bias prior, so the engine must refuse, not estimate.
  ins_cli_test(ref_raw_sim 0 REQUIRES orient_traj SETUP ref_raw_sim
               COMMAND simulate-ai --trajectory ${_out}/orient_traj.csv --reference ${_assets}/trajectories/drive0708_0-300s.csv
                       --scenario ${_bfly} --out ${_out}/ref_raw_shots.csv
               STDOUT "shots .*reference .*drive0708_0-300s.csv")
  ins_cli_test(ref_raw_cal 1 REQUIRES ref_raw_sim
               COMMAND calibrate --measurements ${_out}/ref_raw_shots.csv --scenario ${_bfly} --out ${_out}/ref_raw.json
               MAX_LINES 1 STDERR "ref_raw_shots.csv: (diverged|fringe_ambiguity): no usable estimate")
  # Bad input: keys missing from R.json, not JSON, a result of another sensor.
  file(WRITE ${_out}/r_missing.json "{\"geometry\": \"butterfly\", \"eps_k\": {\"value\": 1e-6, \"sigma\": 1e-6}}\n")
  file(WRITE ${_out}/r_broken.json "{\"geometry\": \"butterfly\", \n")
  ins_cli_test(orientation_missing_key 1 REQUIRES orient_traj
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly} --result ${_out}/r_missing.json
               MAX_LINES 1 STDERR "r_missing.json: missing key 'bias_rad_s'")
  ins_cli_test(orientation_not_json 1 REQUIRES orient_traj
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly} --result ${_out}/r_broken.json
               MAX_LINES 1 STDERR "r_broken.json: not JSON")
  ins_cli_test(orientation_other_sensor 1 REQUIRES orient_cal_mach_zehnder_drive0708
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly}
                       --result ${_out}/mach_zehnder_drive0708.json
               MAX_LINES 1 STDERR "mach_zehnder_drive0708.json: geometry 'mach-zehnder' but .*butterfly_drive0708.toml has 'butterfly'")
  # Same geometry, other priors: a result of another sensor of the same kind.
  file(WRITE ${_out}/r_other_prior.json "{\"geometry\": \"butterfly\", \"eps_k\": {\"value\": 1e-6, \"sigma\": 1e-7}, "
             "\"bias_rad_s\": {\"value\": 1e-6, \"sigma\": 1e-7}, \"parameters\": {\"k_eff_per_m\": {\"prior\": "
             "{\"value\": 16105000.0}}, \"bias_rad_s\": {\"prior\": {\"value\": 0.0}}}}\n")
  ins_cli_test(orientation_other_prior 1 REQUIRES orient_traj
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly} --result ${_out}/r_other_prior.json
               MAX_LINES 1 STDERR "r_other_prior.json: prior k_eff_per_m 16105000 but .*butterfly_drive0708.toml \\[nominal\\] has 16105607.7")
  ins_cli_test(orientation_help 0 COMMAND orientation --help STDOUT "--result")
  # The same evaluation from simulated shots, over seeds (issue 17): mean +- sigma.
  ins_cli_test(orientation_runs_drive 0 REQUIRES orient_cal_butterfly_drive0708
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly}
                       --result ${_out}/butterfly_drive0708.json --runs 10
               STDOUT "from simulated shots \\(10 runs, seeds 7 \\.\\.\\. 16;[^\n]*improvement -?[0-9.]+ \\+- [0-9.]+ % \\(paper: 35 %\\)")
  file(WRITE ${_out}/r_no_values.json "{\"geometry\": \"butterfly\", \"eps_k\": {\"value\": 1e-6, \"sigma\": 1e-7}, "
             "\"bias_rad_s\": {\"value\": 1e-6, \"sigma\": 1e-7}, \"parameters\": {\"k_eff_per_m\": {\"prior\": "
             "{\"value\": 16105607.7}}, \"bias_rad_s\": {\"prior\": {\"value\": 0.0}}}}\n")
  ins_cli_test(orientation_runs_needs_values 1 REQUIRES orient_traj
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly} --result ${_out}/r_no_values.json
                       --runs 2
               MAX_LINES 1 STDERR "r_no_values.json: missing key 'parameters.k_eff_per_m.value' \\(--runs needs every parameter's estimate\\)")
  ins_cli_test(orientation_three_axis 0 REQUIRES orient_cal_butterfly_drive0708
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly}
                       --result ${_out}/butterfly_drive0708.json --runs 3 --three-axis --gyro 5.8e-7:1e-8
               STDOUT "three-axis strapdown \\(3 runs; gyro ARW 5.8e-07[^\n]*attitude RMS about x / y / z: gyro only [0-9.]+ / [0-9.]+ / [0-9.]+ mrad")
  ins_cli_test(orientation_three_axis_needs_runs 2 REQUIRES orient_cal_butterfly_drive0708
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly}
                       --result ${_out}/butterfly_drive0708.json --three-axis
               MAX_LINES 1 STDERR "--runs")
  ins_cli_test(orientation_runs_zero 2 REQUIRES orient_cal_butterfly_drive0708
               COMMAND orientation --trajectory ${_out}/orient_traj.csv --scenario ${_bfly}
                       --result ${_out}/butterfly_drive0708.json --runs 0
               MAX_LINES 1 STDERR "--runs")
endif()

# The same chain on KF-GINS dataset 2's truth attitude (no IMU file ships; the trajectory is
# what a perfect IMU would give along the truth): ins --truth -> simulate-ai -> calibrate ->
# orientation against truth.nav itself, which adds the truth-attitude comparison.
set(_nav ${RAMANBENCH_SHARED_DIR}/data/ins/kfgins_matlab_dataset2/truth.nav)
if(EXISTS ${_nav})
  set(_bfly ${_assets}/scenarios/butterfly_drive0708.toml)
  ins_cli_test(d2_traj 0 SETUP d2_traj COMMAND ins --truth ${_nav} --out ${_out}/d2_traj.csv
               STDOUT "3882 truth records -> 35288 rows every 0.01 s")
  ins_cli_test(d2_sim 0 REQUIRES d2_traj SETUP d2_sim
               COMMAND simulate-ai --trajectory ${_out}/d2_traj.csv --scenario ${_bfly} --out ${_out}/d2_shots.csv
               STDOUT "shots")
  ins_cli_test(d2_cal 0 REQUIRES d2_sim SETUP d2_cal
               COMMAND calibrate --measurements ${_out}/d2_shots.csv --scenario ${_bfly} --out ${_out}/d2.json
               STDOUT "converged")
  string(REPLACE ";" "|" _cmd "${_exe};orientation;--trajectory;${_nav};--scenario;${_bfly};--result;${_out}/d2.json;--plots;${_out}/orient_d2;--out;${_out}/orient_d2.csv")
  add_test(NAME ins_cli.orientation_d2
           COMMAND ${CMAKE_COMMAND} "-DCMD=${_cmd}" -DRESULT=${_out}/d2.json -DSERIES=${_out}/orient_d2.csv
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_orientation.cmake)
  set_tests_properties(ins_cli.orientation_d2 PROPERTIES LABELS cli TIMEOUT 300 FIXTURES_REQUIRED d2_cal)
  # A navigation-grade gyro as the reference along dataset 2's truth, its errors modelled in
  # the scenario: calibrated; the reference noise refuses bad text.
  set(_navgrade ${_assets}/scenarios/butterfly_drive0708_navgrade_reference.toml)
  ins_cli_test(d2_navgrade_sim 0 REQUIRES d2_traj SETUP d2_navgrade_sim
               COMMAND simulate-ai --trajectory ${_out}/d2_traj.csv --scenario ${_navgrade} --reference-noise 5.8e-7:1e-8
                       --out ${_out}/d2_navgrade_shots.csv
               STDOUT "reference itself with gyro errors 5.8e-7:1e-8")
  ins_cli_test(d2_navgrade_cal 0 REQUIRES d2_navgrade_sim
               COMMAND calibrate --measurements ${_out}/d2_navgrade_shots.csv --scenario ${_navgrade} --out ${_out}/d2_navgrade.json
               STDOUT "status converged")
  # A reference file on dataset 2: the truth itself with a navigation-grade gyro's errors.
  ins_cli_test(d2_reference_file_sim 0 REQUIRES d2_traj SETUP d2_reference_file_sim
               COMMAND simulate-ai --trajectory ${_out}/d2_traj.csv --reference ${_out}/d2_traj.csv --scenario ${_navgrade}
                       --reference-noise 5.8e-7:1e-8 --out ${_out}/d2_reffile_shots.csv
               STDOUT "reference .*d2_traj.csv with gyro errors 5.8e-7:1e-8")
  ins_cli_test(d2_reference_file_cal 0 REQUIRES d2_reference_file_sim
               COMMAND calibrate --measurements ${_out}/d2_reffile_shots.csv --scenario ${_navgrade} --out ${_out}/d2_reffile.json
               STDOUT "status converged")
  ins_cli_test(reference_noise_bad 1 REQUIRES d2_traj
               COMMAND simulate-ai --trajectory ${_out}/d2_traj.csv --scenario ${_navgrade} --reference-noise 5.8e-7
                       --out ${_out}/never.csv
               MAX_LINES 1 STDERR "--reference-noise '5.8e-7': expected ARW:WALK")
  ins_cli_test(orientation_runs_d2 0 REQUIRES d2_cal
               COMMAND orientation --trajectory ${_nav} --scenario ${_bfly} --result ${_out}/d2.json --runs 10
               STDOUT "from simulated shots \\(10 runs[^\n]*improvement -?[0-9.]+ \\+- [0-9.]+ %")
  ins_cli_test(truth_excludes_imu 2 COMMAND ins --truth ${_nav} --imu ${_imu} --out ${_out}/x.csv
               MAX_LINES 1 STDERR "--imu excludes --truth")
endif()
