#!/usr/bin/env python3
"""Reads RamanBench series files with h5py (a third-party HDF5 reader) and compares them
with the frames that were written, bit for bit.

  check_h5py.py --tool ramanbench_series_tool --work DIR roundtrip
  check_h5py.py --tool ramanbench_series_tool --work DIR killed

roundtrip: the tool writes FRAMES known frames; every dataset, the x axis with its unit and
the root attributes must equal the tool's dump of the same frames.
killed: the tool records until this script kills it by pid (SIGKILL) after a few blocks; the
file must open in h5py and hold a contiguous prefix of the known frames.
resumed: as killed; then h5py grows the datasets as a kill inside a block write leaves them
(/spectra and /raw by 3 rows, /sequence and /timestamps_s by 2, all unwritten), the tool
continues the file to TOTAL frames, and h5py must read exactly the known frames 0 ... TOTAL-1.
"""
import argparse
import os
import signal
import subprocess
import sys

import h5py
import numpy as np

PIXELS = 2048


def expected(tool, work, frames):
    prefix = os.path.join(work, f"expect{frames}")
    subprocess.run([tool, "expect", prefix, str(frames), str(PIXELS)], check=True)
    load = lambda ext, dt: np.fromfile(f"{prefix}.{ext}", dtype=dt)
    return {
        "counts": load("counts.f64", "<f8").reshape(frames, PIXELS),
        "raw": load("raw.u16", "<u2").reshape(frames, PIXELS),
        "seq": load("seq.u64", "<u8"),
        "t": load("t.f64", "<f8"),
        "x": load("x.f64", "<f8"),
    }


def same_bits(a, b):
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def check_frames(f, want, n):
    errors = []
    if f["spectra"].shape != (n, PIXELS) or f["spectra"].dtype != np.float64:
        errors.append(f"/spectra is {f['spectra'].shape} {f['spectra'].dtype}")
    if not same_bits(f["spectra"][...], want["counts"][:n]):
        errors.append("/spectra differs from the frames written")
    if not same_bits(f["raw"][...], want["raw"][:n]):
        errors.append("/raw differs")
    if not same_bits(f["sequence"][...], want["seq"][:n]):
        errors.append("/sequence differs")
    if not same_bits(f["timestamps_s"][...], want["t"][:n]):
        errors.append("/timestamps_s differs")
    if not same_bits(f["x"][...], want["x"]):
        errors.append("/x differs")
    if f["x"].attrs.get("unit") != "nm":
        errors.append(f"/x unit is {f['x'].attrs.get('unit')!r}")
    return errors


def check_metadata(f):
    want = {
        "format": "ramanbench-series-1",
        "instrument": "simulated Ocean Optics USB2000+",
        "serial": "SIM-0042",
        "integration_ms": 1.25,
        "excitation_nm": 785.0,
        "power_mw": 99.5,
        "start_time_utc": "2026-12-14T22:31:05.123Z",
        "software_version": "RamanBench test",
    }
    return [f"attribute {k} is {f.attrs.get(k)!r}, expected {v!r}" for k, v in want.items() if f.attrs.get(k) != v]


def roundtrip(tool, work):
    frames = 1000
    path = os.path.join(work, "roundtrip.h5")
    subprocess.run([tool, "write", path, str(frames), str(PIXELS)], check=True, stdout=subprocess.DEVNULL)
    want = expected(tool, work, frames)
    with h5py.File(path, "r") as f:
        errors = check_frames(f, want, frames) + check_metadata(f)
        if f["spectra"].chunks is None or f["spectra"].maxshape[0] is not None:
            errors.append("/spectra is not chunked and extendible")
        # The comparison itself must see a change in the last bit of one value.
        nudged = dict(want, counts=want["counts"].copy())
        nudged["counts"][frames - 1, PIXELS - 1] = np.nextafter(nudged["counts"][frames - 1, PIXELS - 1], np.inf)
        if not check_frames(f, nudged, frames):
            errors.append("the comparison did not notice a one-ulp change")
    return errors, f"{frames} frames"


def killed(tool, work, path=None):
    path = path or os.path.join(work, "killed.h5")
    proc = subprocess.Popen([tool, "stream", path, str(PIXELS)], stdout=subprocess.PIPE, text=True)
    try:
        last = 0
        for line in proc.stdout:  # "written N" after each block the tool sees flushed
            last = int(line.split()[1])
            if last >= 64:
                break
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    if proc.returncode != -signal.SIGKILL:
        return [f"the tool ended with {proc.returncode} before it was killed"], ""
    # The writer never closed the file, so its superblock still says "open for writing": a
    # plain open is refused, pointing at h5clear, and an SWMR-read open (what h5py documents
    # for a file a writer left) reads it.
    try:
        h5py.File(path, "r").close()
        return ["a plain open of a file its writer never closed succeeded; the writer is not in SWMR mode"], ""
    except OSError as e:
        if "h5clear" not in str(e):
            return [f"a plain open failed without pointing at h5clear: {e}"], ""
    with h5py.File(path, "r", libver="latest", swmr=True) as f:
        n = f["sequence"].shape[0]
        if n < last:
            return [f"{n} frames in the file, {last} were reported written before the kill"], ""
        want = expected(tool, work, n)
        return check_frames(f, want, n) + check_metadata(f), f"{n} frames after SIGKILL ({last} reported written)"


def resumed(tool, work):
    path = os.path.join(work, "resumed.h5")
    errors, what = killed(tool, work, path)
    if errors:
        return errors, what
    # A resume to the frames already there finishes the file (no rows cut, the writing mark
    # cleared); h5py then opens it for writing and appends rows no frame filled, which the next
    # resume must cut.
    with h5py.File(path, "r", libver="latest", swmr=True) as f:
        n = f["sequence"].shape[0]
    r = subprocess.run([tool, "resume", path, str(n), str(PIXELS)], capture_output=True, text=True)
    if r.returncode != 0 or f"continued after {n} frames, 0 rows cut" not in r.stdout:
        return [f"resume to {n} frames said ({r.returncode}) {r.stdout.strip()!r} {r.stderr.strip()!r}"], ""
    with h5py.File(path, "r+") as f:
        if f["sequence"].shape[0] != n:
            return [f"the finished file has {f['sequence'].shape[0]} frames, expected {n}"], ""
        for name, grow in (("spectra", 3), ("raw", 3), ("sequence", 2), ("timestamps_s", 2)):
            f[name].resize(n + grow, axis=0)
    total = n + 200
    r = subprocess.run([tool, "resume", path, str(total), str(PIXELS)], capture_output=True, text=True)
    if r.returncode != 0:
        return [f"resume failed ({r.returncode}): {r.stderr.strip()}"], ""
    if f"continued after {n} frames, 3 rows cut" not in r.stdout:
        return [f"the tool said {r.stdout.strip()!r}, expected it to continue after {n} frames and cut 3 rows"], ""
    with h5py.File(path, "r") as f:
        want = expected(tool, work, total)
        return check_frames(f, want, total) + check_metadata(f), f"{total} frames after SIGKILL at {n}, 3 cut rows and a resume"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("case", choices=["roundtrip", "killed", "resumed"])
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    for name in os.listdir(a.work):
        os.remove(os.path.join(a.work, name))
    errors, what = {"roundtrip": roundtrip, "killed": killed, "resumed": resumed}[a.case](a.tool, a.work)
    for e in errors:
        print(f"check_h5py {a.case}: {e}", file=sys.stderr)
    if errors:
        return 1
    print(f"check_h5py {a.case}: h5py {h5py.version.version} reads {what} bit for bit")
    return 0


if __name__ == "__main__":
    sys.exit(main())
