# Runs `ramanbench orientation` (CMD, arguments joined by '|') and checks its figures against
# bounds derived from the truth: the calibrated RMS is below the uncalibrated one; the
# improvement is inside (0, 100) % and equals, within 0.5 points, the closed-form figure the
# command prints; and it is within TOL points of the value predicted from R.json alone by the
# bias residuals (RESULT: the calibrate JSON, whose "truth" section holds truth and error), so
# a wrong sign, unit or axis in the command shows up. The scale term's share is what TOL allows.
string(REPLACE "|" ";" command "${CMD}")
execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit code ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
set(num "[-+0-9.eE]+")
if(NOT out MATCHES "vs integrated reference rate \\(simulator truth\\): RMS uncalibrated (${num}) mrad \\(max ${num}\\), calibrated (${num}) mrad \\(max ${num}\\): improvement (${num}) % \\(paper: 35 %\\)")
  message(FATAL_ERROR "no comparison line in:\n${out}")
endif()
set(rms_unc ${CMAKE_MATCH_1})
set(rms_cal ${CMAKE_MATCH_2})
set(impr ${CMAKE_MATCH_3})
if(NOT out MATCHES "improvement predicted from the residual errors: (${num}) %")
  message(FATAL_ERROR "no prediction line in:\n${out}")
endif()
set(pred ${CMAKE_MATCH_1})

file(READ ${RESULT} json)
string(JSON b_truth GET "${json}" truth bias_rad_s truth)
string(JSON b_err GET "${json}" truth bias_rad_s error)       # estimate - truth
string(JSON b_prior GET "${json}" parameters bias_rad_s prior value)

# cmake has no floating-point arithmetic; python3 is on every CI machine (python3-pymodbus).
set(py "")
foreach(v rms_unc rms_cal impr pred b_truth b_err b_prior)
  string(APPEND py "${v}=${${v}}\n")
endforeach()
find_program(PYTHON3 python3 REQUIRED)
string(APPEND py "
bias_only = 100.0 * (1.0 - abs(b_err) / abs(b_truth - b_prior))
bad = []
if not (rms_cal < rms_unc): bad.append('calibrated RMS %g >= uncalibrated %g' % (rms_cal, rms_unc))
if not (0.0 < impr < 100.0): bad.append('improvement %g %% outside (0, 100)' % impr)
if abs(impr - pred) > 0.5: bad.append('improvement %g %% vs closed form %g %%' % (impr, pred))
if abs(impr - bias_only) > ${TOL}: bad.append('improvement %g %% vs %g %% from the R.json bias residuals (tolerance ${TOL})' % (impr, bias_only))
print('improvement %.2f %%, closed form %.2f %%, from R.json bias residuals %.2f %%' % (impr, pred, bias_only))
if bad:
    print('; '.join(bad)); raise SystemExit(1)
")
execute_process(COMMAND ${PYTHON3} -c "${py}" RESULT_VARIABLE prc OUTPUT_VARIABLE pout ERROR_VARIABLE perr)
message(STATUS "${pout}")
if(NOT prc EQUAL 0)
  message(FATAL_ERROR "${pout}${perr}\ncommand output:\n${out}")
endif()
