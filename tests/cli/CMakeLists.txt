# The command line is a public interface: these tests run the real binary and check exit
# codes and messages (docs/cli.md, "Exit codes": usage errors are one line and exit code 2).

include(${CMAKE_SOURCE_DIR}/tests/cli/expect_exit_test.cmake)
function(cli_test name exit)
  expect_exit_test(cli.${name} $<TARGET_FILE:ramanbench> cli 1500 ${exit} ${ARGN})
endfunction()

set(_data ${CMAKE_SOURCE_DIR}/assets/demo/polystyrene_enlighten.csv)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${_out})

cli_test(version 0 COMMAND --version STDOUT "RamanBench [0-9]+\\.[0-9]+\\.[0-9]+")
cli_test(help 0 COMMAND --help STDOUT "convert.*demo|demo.*convert")
cli_test(no_subcommand 2 COMMAND MAX_LINES 1 STDERR "error")
cli_test(unknown_subcommand 2 COMMAND frobnicate MAX_LINES 1 STDERR "frobnicate")
cli_test(unknown_option 2 COMMAND --frobnicate MAX_LINES 1 STDERR "frobnicate")
cli_test(unknown_option_in_subcommand 2 COMMAND convert ${_data} --to csv --out x.csv --bogus MAX_LINES 1 STDERR "bogus")
foreach(_sub convert demo)
  cli_test(help_${_sub} 0 COMMAND ${_sub} --help STDOUT "Usage|Options")
endforeach()
cli_test(convert_missing_input 2 COMMAND convert /nonexistent.csv --to csv --out x.csv MAX_LINES 1 STDERR "nonexistent")
cli_test(convert_bad_format 1 COMMAND convert ${_data} --to xls --out ${_out}/x.xls MAX_LINES 1 STDERR "--to")
cli_test(convert_to_stdout 0 COMMAND convert ${_data} --to csv --out - STDOUT "^# [^\n]*\n.*\n[0-9.]+,[0-9.e+-]+\n" STDERR "-> - \\[csv\\]")
foreach(_fmt csv jdx json)
  cli_test(convert_to_${_fmt} 0 COMMAND convert ${_data} --to ${_fmt} --out ${_out}/ps.${_fmt} STDOUT "2002 points")
endforeach()
cli_test(demo_bad_out 1 COMMAND demo --out /proc/version/x MAX_LINES 1 STDERR "cannot create")

# process: the files it writes, the reference peak count, batches, and named flag errors.
set(_ps ${CMAKE_SOURCE_DIR}/tests/data/raman/enlighten/polystyrene.csv)
set(_cy ${CMAKE_SOURCE_DIR}/tests/data/raman/enlighten/cyclohexane.csv)
cli_test(process_polystyrene 0 COMMAND process ${_ps} --out ${_out}/proc --fit pseudo-voigt --force
         STDOUT "2002 points, baseline arpls \\(51 iterations, not converged\\), 12 peaks")
cli_test(process_batch 0 COMMAND process ${_ps} ${_cy} --out ${_out}/proc-batch --baseline asls --no-png --force
         STDOUT "polystyrene.csv: 2002 points, baseline asls \\(8 iterations, converged\\)")
cli_test(process_bad_lam 1 COMMAND process ${_ps} --out ${_out}/proc-bad --lam -1 MAX_LINES 1 STDERR "--lam: must be > 0")
cli_test(process_bad_baseline 1 COMMAND process ${_ps} --out ${_out}/proc-bad --baseline fancy MAX_LINES 1 STDERR "--baseline")
cli_test(process_bad_smooth 1 COMMAND process ${_ps} --out ${_out}/proc-bad --smooth savgol:10:3 MAX_LINES 1 STDERR "odd")
cli_test(process_bad_standard 1 COMMAND process ${_ps} --out ${_out}/proc-bad --standard unobtainium MAX_LINES 1 STDERR "--standard")
# Outputs are never overwritten by surprise (issue 16): two inputs with one stem are refused
# before anything is written, and files a run did not write need --force; a run that writes
# nothing leaves no folder; --smooth numbers are reported as given.
file(MAKE_DIRECTORY ${_out}/same-stem/a ${_out}/same-stem/b)
file(COPY ${_ps} DESTINATION ${_out}/same-stem/a)
file(WRITE ${_out}/same-stem/b/polystyrene.jdx "")
cli_test(process_stem_collision 1 COMMAND process ${_out}/same-stem/a/polystyrene.csv ${_out}/same-stem/b/polystyrene.jdx
         --out ${_out}/same-stem/out MAX_LINES 1
         STDERR "a/polystyrene.csv and .*b/polystyrene.jdx would both write .*same-stem/out/polystyrene\\.\\*")
cli_test(process_same_file_twice 1 COMMAND process ${_ps} ${_ps} --out ${_out}/same-stem/twice MAX_LINES 1
         STDERR "polystyrene.csv and .*polystyrene.csv would both write")
cli_test(process_smooth_too_large 1 COMMAND process ${_ps} --out ${_out}/proc-bad --smooth savgol:99999999999:2 MAX_LINES 1
         STDERR "--smooth: savgol window '99999999999' is too large")
# NaN and infinity are never a value of a numeric option (issue 16): --for nan meant "emit
# forever"; messages are one short line.
cli_test(laser_for_nan 2 COMMAND laser --uri sim:laser on --power 10 --for nan MAX_LINES 1 STDERR "^ramanbench: error: --for: must be > 0, not 'nan'")
cli_test(laser_for_inf 2 COMMAND laser --uri sim:laser on --power 10 --for 1e999 MAX_LINES 1 STDERR "--for: must be a finite number, not '1e999'")
cli_test(laser_for_zero 2 COMMAND laser --uri sim:laser on --power 10 --for 0 MAX_LINES 1
         STDERR "^ramanbench: error: --for: must be > 0, not '0' \\(try 'ramanbench --help'\\)\n$")
cli_test(process_height_nan 2 COMMAND process ${_ps} --out ${_out}/proc-bad --height nan MAX_LINES 1
         STDERR "--height: must be a finite number, not 'nan'")
cli_test(process_lam_inf 2 COMMAND process ${_ps} --out ${_out}/proc-bad --lam inf MAX_LINES 1
         STDERR "--lam: must be a finite number, not 'inf'")
cli_test(process_crop_inf 1 COMMAND process ${_ps} --out ${_out}/proc-bad --crop -inf:inf MAX_LINES 1 STDERR "--crop: '-inf:inf'")
cli_test(ins_outage_inf 1 COMMAND ins --imu ${_ps} --gnss ${_ps} --out ${_out}/x.csv --outage inf:10 MAX_LINES 1 STDERR "--outage 'inf:10'")
add_test(NAME cli.process_no_surprise
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ramanbench> -DINPUT=${_ps} -DOUT=${_out}/no-surprise
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_process_no_surprise.cmake)
set_tests_properties(cli.process_no_surprise PROPERTIES LABELS cli)
add_test(NAME cli.process_outputs COMMAND ${CMAKE_COMMAND} -DDIR=${_out}/proc -DSTEM=polystyrene -DPEAKS=12
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_process_outputs.cmake)
set_tests_properties(cli.process_outputs PROPERTIES LABELS cli DEPENDS cli.process_polystyrene)
# One unfittable line never fails a spectrum (issue 16): per-line fit_status in STEM.peaks.csv,
# read back with Python's csv and json modules.
if(RAMANBENCH_PYTHON3)
  add_test(NAME cli.process_fit_status
           COMMAND ${RAMANBENCH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_fit_status.py $<TARGET_FILE:ramanbench>
                   ${CMAKE_SOURCE_DIR}/tests/data/raman/ramanchada2/FMNT-M_Ho785__Sil10_iR785_OP01_6000msx4.txt ${_out}/fit-status)
  set_tests_properties(cli.process_fit_status PROPERTIES LABELS cli)
endif()
