#!/usr/bin/env python3
"""`process --fit` never fails a spectrum for one line (issue 16, item 9).

Run as: check_fit_status.py RAMANBENCH EDGE_SPECTRUM OUT_DIR

1. The real spectrum EDGE_SPECTRUM (ramanchada2's Sil10) has lines a few samples wide; with a
   pseudo-Voigt their ±3 FWHM windows held 5 samples where the model needs 6, and the whole
   spectrum failed. Now it exits 0, writes every file, and every line has a fit.
2. A 5-sample spectrum cannot hold a pseudo-Voigt on a constant background (6 parameters + 1):
   its line gets a row with empty fit columns and a fit_status that says why, a warning names
   it, the other files are written, and the exit code is 0. A Gaussian (5 samples needed) fits.
The CSV is read with Python's csv module and the JSON with Python's json module.
"""
import csv
import json
import pathlib
import subprocess
import sys

exe, edge, out = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=120)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


FIT_COLUMNS = ["fit_center", "fit_fwhm", "fit_height", "fit_area"]

# 1. The real spectrum.
r = run("process", str(edge), "--fit", "pseudo-voigt", "--out", str(out / "sil10"), "--force")
check(r.returncode == 0, f"Sil10 pseudo-voigt: exit {r.returncode}: {r.stderr}")
stem = edge.stem
for ext in ["csv", "peaks.csv", "jdx", "json", "png"]:
    check((out / "sil10" / f"{stem}.{ext}").is_file(), f"Sil10: {stem}.{ext} not written")
if r.returncode == 0:
    table = rows(out / "sil10" / f"{stem}.peaks.csv")
    check(len(table) > 0, "Sil10: no peaks")
    for row in table:
        check(all(row[c] != "" for c in FIT_COLUMNS), f"Sil10: line at {row['position']} has empty fit columns: {row}")
        check(row["fit_status"] != "" and not row["fit_status"].startswith("not fitted"),
              f"Sil10: line at {row['position']}: fit_status '{row['fit_status']}'")
    meta = json.loads((out / "sil10" / f"{stem}.json").read_text())
    check(len(meta["processing"]["fit_status"]) == len(table), "Sil10: JSON fit_status does not list every line")

# 2. Too short for the model.
five = out / "five.csv"
five.parent.mkdir(parents=True, exist_ok=True)
five.write_text("x,y\n0,0\n1,1\n2,10\n3,1\n4,0\n")
r = run("process", str(five), "--fit", "pseudo-voigt", "--baseline", "none", "--out", str(out / "five"), "--force")
check(r.returncode == 0, f"five pseudo-voigt: exit {r.returncode}: {r.stderr}")
expected = "not fitted: the spectrum has 5 samples where pseudo-voigt on a constant background needs 6"
check(f"warning: {five}: peak at 2: {expected}" in r.stderr, f"five: no warning naming the line: {r.stderr!r}")
for ext in ["csv", "peaks.csv", "jdx", "json", "png"]:
    check((out / "five" / f"five.{ext}").is_file(), f"five: five.{ext} not written")
table = rows(out / "five" / "five.peaks.csv") if (out / "five" / "five.peaks.csv").is_file() else []
check(len(table) == 1, f"five: {len(table)} peak rows, expected 1")
if table:
    row = table[0]
    check(row["position"] == "2", f"five: line at {row['position']}")
    check(all(row[c] == "" for c in FIT_COLUMNS), f"five: fit columns not empty: {row}")
    check(row["fit_status"] == expected, f"five: fit_status '{row['fit_status']}'")
r = run("process", str(five), "--fit", "gaussian", "--baseline", "none", "--out", str(out / "five-g"), "--force")
check(r.returncode == 0 and "warning" not in r.stderr, f"five gaussian: exit {r.returncode}: {r.stderr}")
table = rows(out / "five-g" / "five.peaks.csv") if r.returncode == 0 else []
check(len(table) == 1 and table[0]["fit_center"] != "" and abs(float(table[0]["fit_center"]) - 2) < 1e-6,
      f"five gaussian: {table}")

for f in failures:
    print("check_fit_status:", f, file=sys.stderr)
print(f"check_fit_status: {len(failures)} failure(s)")
sys.exit(1 if failures else 0)
