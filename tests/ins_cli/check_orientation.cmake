# Runs `ramanbench orientation` (CMD, arguments joined by '|', writing its series to SERIES)
# and checks it against what R.json alone implies (RESULT: the calibrate output, whose
# "truth" section holds the simulator's true k_eff and bias). For the single-axis model the
# angle error of a parameter set is exactly
#   e(t) = (k_true - k)/k (theta(t) - theta(0)) + (b_true - b)/(1 + eps) (t - t0),
# so the calibrated and uncalibrated angles in SERIES must follow it sample by sample, and
# the printed improvement must equal the RMS ratio it gives. When R.json marks the bias and
# k_eff as calibrated, the calibrated RMS must also be below the uncalibrated one.
string(REPLACE "|" ";" command "${CMD}")
execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit code ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
set(num "[-+0-9.eE]+")
if(NOT out MATCHES "vs integrated reference rate \\(simulator truth\\): RMS uncalibrated (${num}) mrad \\(max ${num}\\), calibrated (${num}) mrad \\(max ${num}\\): improvement (${num}) % \\(paper: 35 %\\)")
  message(FATAL_ERROR "no comparison line in:\n${out}")
endif()
set(impr ${CMAKE_MATCH_3})
# cmake has no floating-point arithmetic; python3 is on every CI machine (python3-pymodbus).
find_program(PYTHON3 python3 REQUIRED)
set(py "
import csv, json, math
r = json.load(open(r'${RESULT}'))
p, tr = r['parameters'], r['truth']
k_hat, eps_hat, b_hat = r['k_eff_per_m']['value'], r['eps_k']['value'], r['bias_rad_s']['value']
k_true, b_true = tr['k_eff_per_m']['truth'], tr['bias_rad_s']['truth']
k_nom, b_nom = p['k_eff_per_m']['prior']['value'], p['bias_rad_s']['prior']['value']
one_eps_nom = (1 + eps_hat) * k_nom / k_hat
a_cal, c_cal = (k_true - k_hat) / k_hat, (b_true - b_hat) / (1 + eps_hat)
a_unc, c_unc = (k_true - k_nom) / k_nom, (b_true - b_nom) / one_eps_nom
rows = list(csv.DictReader(open(r'${SERIES}')))
t0, th0 = float(rows[0]['t']), float(rows[0]['theta_ref'])
s_cal = s_unc = worst = 0.0
for row in rows:
    t, th = float(row['t']) - t0, float(row['theta_ref']) - th0
    e_cal, e_unc = a_cal * th + c_cal * t, a_unc * th + c_unc * t
    got_cal = float(row['theta_calibrated']) - float(row['theta_ref'])
    got_unc = float(row['theta_uncalibrated']) - float(row['theta_ref'])
    worst = max(worst, abs(got_cal - e_cal), abs(got_unc - e_unc))
    s_cal += e_cal * e_cal; s_unc += e_unc * e_unc
pred = 100 * (1 - math.sqrt(s_cal / s_unc))
impr = ${impr}
print('improvement %.2f %%, from R.json %.2f %%; worst sample deviation %.3g rad over %d samples' % (impr, pred, worst, len(rows)))
bad = []
if worst > 1e-8: bad.append('angles deviate from the closed form by %g rad' % worst)
if abs(impr - pred) > 0.1: bad.append('printed improvement %g %% vs %g %% from R.json' % (impr, pred))
if p['k_eff_per_m']['calibrated'] and p['bias_rad_s']['calibrated']:
    if not (0 < impr < 100): bad.append('calibrated run, yet improvement %g %% is outside (0, 100)' % impr)
else:
    print('bias or k_eff not calibrated in R.json: no gain required')
if bad:
    print('; '.join(bad)); raise SystemExit(1)
")
execute_process(COMMAND ${PYTHON3} -c "${py}" RESULT_VARIABLE prc OUTPUT_VARIABLE pout ERROR_VARIABLE perr)
message(STATUS "${pout}")
if(NOT prc EQUAL 0)
  message(FATAL_ERROR "${pout}${perr}\ncommand output:\n${out}")
endif()
