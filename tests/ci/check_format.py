#!/usr/bin/env python3
"""The tree follows .clang-format: every C++ source and header outside build folders is already
what clang-format makes of it. Prints each file that is not, with the command that fixes it.
Usage: check_format.py CLANG_FORMAT SOURCE_DIR"""
import os
import subprocess
import sys

clang_format, root = sys.argv[1], os.path.abspath(sys.argv[2])
skip = {".git", "build", "node_modules"}
files = []
for top in ("base", "spectra", "calibration", "instruments", "app", "tests"):
    for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
        dirnames[:] = [d for d in dirnames if d not in skip and not d.startswith("build")]
        files += [os.path.join(dirpath, f) for f in filenames if f.endswith((".cpp", ".hpp", ".h"))]
bad = []
for i in range(0, len(files), 50):
    batch = sorted(files)[i:i + 50]
    r = subprocess.run([clang_format, "--dry-run", "--Werror", "--style=file"] + batch, capture_output=True, text=True)
    if r.returncode != 0:
        bad += sorted({line.split(":")[0] for line in r.stderr.splitlines() if line.startswith(root)})
for f in bad:
    print(f"{os.path.relpath(f, root)}: not formatted ({os.path.basename(clang_format)} -i --style=file {os.path.relpath(f, root)})")
print(f"# {len(files)} files checked, {len(bad)} not formatted", file=sys.stderr)
sys.exit(1 if bad or not files else 0)
