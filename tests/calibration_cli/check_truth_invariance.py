#!/usr/bin/env python3
"""`calibrate` cannot read [truth] (issue 17, item 5).

Run as: check_truth_invariance.py RAMANBENCH MEASUREMENTS SCENARIO OUT_DIR

The same measurements are calibrated three times: with the scenario's [truth], with a
different [truth], and with none. Every estimate in R.json (parameters, k_eff, bias, lambda,
sensitivity, consistency apart from the truth-based NEES) must be identical to the last bit;
R.json has a `truth` key exactly when the scenario has a [truth].
"""
import json
import pathlib
import re
import subprocess
import sys

exe, measurements, scenario, out = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3]), pathlib.Path(sys.argv[4])
out.mkdir(parents=True, exist_ok=True)
text = scenario.read_text()
truth = re.search(r"^\[truth\]\n(?:[^\[\n].*\n|\n)*", text, re.M)
if not truth:
    sys.exit(f"check_truth_invariance: {scenario} has no [truth] table")
variants = {
    "present": text,
    "changed": text.replace(truth.group(0), truth.group(0)
                            .replace("k_eff_per_m = 16105750.0", "k_eff_per_m = 16105900.0")
                            .replace("bias_rad_s = 1.5e-6", "bias_rad_s = -3e-6")),
    "removed": text.replace(truth.group(0), ""),
}
if variants["changed"] == text:
    sys.exit("check_truth_invariance: the changed [truth] did not change (keys not found)")

reports = {}
for name, body in variants.items():
    path = out / f"{name}.toml"
    path.write_text(body)
    r = subprocess.run([exe, "calibrate", "--measurements", measurements, "--scenario", str(path),
                        "--out", str(out / f"{name}.json")], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"check_truth_invariance: {name}: exit {r.returncode}: {r.stderr}")
    reports[name] = json.loads((out / f"{name}.json").read_text())

failures = []
for name, rep in reports.items():
    has = "truth" in rep
    if has != (name != "removed"):
        failures.append(f"{name}: R.json {'has' if has else 'lacks'} a truth key")


def estimates(rep):
    rep = dict(rep)
    for k in ("truth", "scenario"):
        rep.pop(k, None)
    rep["consistency"] = {k: v for k, v in rep["consistency"].items() if not k.startswith("final_nees")}
    return rep


base = estimates(reports["present"])
for name in ("changed", "removed"):
    if estimates(reports[name]) != base:
        diff = [k for k in base if estimates(reports[name]).get(k) != base[k]]
        failures.append(f"{name}: estimates differ from the run with [truth] in {diff}")
# The comparison itself notices a change in the last bit of one estimate.
nudged = json.loads(json.dumps(base))
v = nudged["k_eff_per_m"]["value"]
nudged["k_eff_per_m"]["value"] = float.fromhex(v.hex()[:-1] + ("1" if v.hex()[-1] != "1" else "2"))
if nudged == base:
    failures.append("the comparison did not notice a one-ulp change")

for f in failures:
    print("check_truth_invariance:", f, file=sys.stderr)
print(f"check_truth_invariance: k_eff {base['k_eff_per_m']['value']!r} in all three runs; {len(failures)} failure(s)")
sys.exit(1 if failures else 0)
