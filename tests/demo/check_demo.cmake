# Runs `ramanbench demo --out OUT_ARG` from the working directory WORKDIR (created empty; not
# the checkout) and checks what it wrote. OUT_ARG may be relative (to WORKDIR, as a user types
# it) or absolute. -DEXE -DWORKDIR -DOUT_ARG -DSCENARIO -DPYTHON3
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
if(IS_ABSOLUTE "${OUT_ARG}")
  set(OUT "${OUT_ARG}")
  file(REMOVE_RECURSE ${OUT})
else()
  set(OUT "${WORKDIR}/${OUT_ARG}")
endif()
execute_process(COMMAND ${EXE} demo --out ${OUT_ARG} WORKING_DIRECTORY ${WORKDIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo exited ${rc}\nstdout:\n${out}\nstderr:\n${err}")
endif()
foreach(f calibration/R.json calibration/shots.csv calibration/estimates.png demo_plan.toml batch/summary.csv
          batch/journal.jsonl batch/rb-film_sweep.csv batch/rb-film_sweep.png batch/sweep_report.md)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "demo did not write ${f}\n${out}")
  endif()
endforeach()

# lambda_opt within 3 sigma of the scenario's truth, 4 pi / k_eff(truth).
execute_process(COMMAND ${PYTHON3} -c "
import json, math, sys, tomllib
r = json.load(open(sys.argv[1]))['lambda_opt_nm']
k = tomllib.load(open(sys.argv[2], 'rb'))['truth']['k_eff_per_m']
truth = 4 * math.pi / k * 1e9
ok = abs(r['value'] - truth) <= 3 * r['sigma'] and 0 < r['sigma'] < 0.01
print(f\"lambda_opt {r['value']:.6f} +- {r['sigma']:.2g} nm, truth {truth:.6f} nm\")
sys.exit(0 if ok else 1)
" ${OUT}/calibration/R.json ${SCENARIO} RESULT_VARIABLE lrc OUTPUT_VARIABLE lout ERROR_VARIABLE lerr)
if(NOT lrc EQUAL 0)
  message(FATAL_ERROR "calibration check failed: ${lout}${lerr}")
endif()

# summary.csv: a header and exactly the 24 planned spectra (two film models, 4 excitations,
# 3 repeats), each file present and readable.
file(STRINGS ${OUT}/batch/summary.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 25)
  message(FATAL_ERROR "summary.csv has ${n} lines, expected a header and 24 rows")
endif()
list(GET rows 0 header)
string(REPLACE "," ";" cols "${header}")
list(FIND cols file file_col)
if(file_col LESS 0)
  message(FATAL_ERROR "summary.csv has no 'file' column: ${header}")
endif()
list(REMOVE_AT rows 0)
set(stems "")
foreach(r IN LISTS rows)
  string(REPLACE "," ";" cells "${r}")
  list(GET cells ${file_col} stem)
  list(APPEND stems ${stem})
  foreach(ext csv jdx json peaks.csv png)
    if(NOT EXISTS ${OUT}/batch/${stem}.${ext})
      message(FATAL_ERROR "summary row ${stem}: ${stem}.${ext} missing")
    endif()
  endforeach()
  execute_process(COMMAND ${EXE} convert ${OUT}/batch/${stem}.jdx --to json --out ${OUT}/check.json
                  RESULT_VARIABLE crc OUTPUT_QUIET ERROR_VARIABLE cerr)
  if(NOT crc EQUAL 0)
    message(FATAL_ERROR "${stem}.jdx does not read back: ${cerr}")
  endif()
endforeach()
list(REMOVE_DUPLICATES stems)
list(LENGTH stems distinct)
if(NOT distinct EQUAL 24)
  message(FATAL_ERROR "summary.csv lists ${distinct} distinct spectra, expected 24")
endif()
foreach(film rb-film rb-film-physics)
  foreach(ex 325.00 735.00 1100.00 780.24)
    if(NOT stems MATCHES "(^|;)${film}_ex${ex}nm_r001;${film}_ex${ex}nm_r002;${film}_ex${ex}nm_r003")
      message(FATAL_ERROR "the ${film} ${ex} nm spectra are not all there: ${stems}")
    endif()
  endforeach()
endforeach()

# The demo fits every band (pseudo-Voigt): each STEM.peaks.csv has a fit_status per line, and
# a line without fit values says why (read with Python's csv module).
execute_process(COMMAND ${PYTHON3} -c "
import csv, glob, sys
files = sorted(glob.glob(sys.argv[1] + '/*.peaks.csv'))
lines = fitted = 0
bad = []
for f in files:
    rows = list(csv.DictReader(open(f, newline='')))
    for r in rows:
        lines += 1
        has_fit = r.get('fit_center', '') != ''
        fitted += has_fit
        status = r.get('fit_status', '')
        if not status or (not has_fit and not status.startswith('not fitted')):
            bad.append(f'{f}: line at {r[\"position\"]}: fit_status {status!r}')
    if rows and not any(r.get('fit_center', '') for r in rows):
        bad.append(f'{f}: no line fitted')
print(f'{len(files)} peak tables, {lines} lines, {fitted} fitted')
print(*bad, sep='\\n')
sys.exit(0 if files and not bad else 1)
" ${OUT}/batch RESULT_VARIABLE frc OUTPUT_VARIABLE fout ERROR_VARIABLE ferr)
if(NOT frc EQUAL 0)
  message(FATAL_ERROR "peak fits in the demo: ${fout}${ferr}")
endif()

# The sweep report covers every excitation of both film models and names the best one; the
# paper's claim gets one of the three verdicts on each, and the report says what the
# simulation put in.
foreach(film rb-film rb-film-physics)
  file(READ ${OUT}/batch/${film}_sweep.csv sweep)
  foreach(ex 325 735 1100 780.24)
    if(NOT sweep MATCHES "\n${ex}[0-9.]*,3,")
      message(FATAL_ERROR "${film}_sweep.csv has no ${ex} nm rows:\n${sweep}")
    endif()
  endforeach()
endforeach()
file(READ ${OUT}/batch/sweep_report.md report)
string(REGEX MATCHALL "\\): (supported|contradicted|inconclusive)\\. Supported means" verdicts "${report}")
list(LENGTH verdicts nverdicts)
if(NOT nverdicts EQUAL 2)
  message(FATAL_ERROR "sweep_report.md has ${nverdicts} verdicts on the claim, expected one per film model:\n${report}")
endif()
if(NOT report MATCHES "Simulated sample 'rb-film' \\(inputs of the simulation" OR
   NOT report MATCHES "Simulated sample 'rb-film-physics'")
  message(FATAL_ERROR "sweep_report.md does not say what the simulation put in:\n${report}")
endif()
if(NOT out MATCHES "<- best SNR" OR NOT out MATCHES "Paper's claim" OR NOT out MATCHES "demo finished in")
  message(FATAL_ERROR "the demo's summary table is incomplete:\n${out}")
endif()

# The plan it wrote is an ordinary plan whose paths hold wherever it is read from: checked
# from the file system root, with the plan named by its absolute path.
execute_process(COMMAND ${EXE} acquire --plan ${OUT}/demo_plan.toml --out ${OUT}/recheck --check WORKING_DIRECTORY /
                RESULT_VARIABLE prc OUTPUT_VARIABLE pout ERROR_VARIABLE perr)
if(NOT prc EQUAL 0 OR NOT pout MATCHES "24 spectra planned")
  message(FATAL_ERROR "demo_plan.toml does not load from another folder (exit ${prc}):\n${pout}${perr}")
endif()
