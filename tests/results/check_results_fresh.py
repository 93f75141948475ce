#!/usr/bin/env python3
"""The main job's committed results (tools/vf2hil/results/main-job/summary.json, which the README is written from)
are what the code does now: run `vf2d --board sim --scenario ibeam-blast` (lockstep, deterministic) and compare every
key but the wall-clock ones. A change of behaviour then fails here until the results and the README are refreshed
(tools/scripts/refresh-results.sh main-job). Negative control: the comparison must flag a committed summary with one
figure changed.

Usage: check_results_fresh.py VF2D RESULTS_DIR SCRATCH_DIR
"""
import json
import shutil
import subprocess
import sys
from pathlib import Path

vf2d, results, scratch = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
# Measured in wall-clock time, where the run wrote, or which build ran it: differ between runs, machines and commits.
MACHINE_KEYS = {"wall_s", "step_p50_us", "step_p99_us", "step_max_us", "telemetry_csv", "summary_json",
                "vf2_version", "commit", "build_type"}


def differences(committed, fresh, prefix=""):
    out = []
    for key in sorted(set(committed) | set(fresh)):
        if key in MACHINE_KEYS:
            continue
        a, b = committed.get(key, "<absent>"), fresh.get(key, "<absent>")
        if isinstance(a, dict) and isinstance(b, dict):
            out += differences(a, b, f"{prefix}{key}.")
        elif a != b:
            out.append(f"{prefix}{key}: committed {a!r}, now {b!r}")
    return out


if scratch.exists():
    shutil.rmtree(scratch)
p = subprocess.run([vf2d, "--board", "sim", "--scenario", "ibeam-blast", "--out", str(scratch / "run")],
                   capture_output=True, text=True)
if p.returncode != 0:
    print(p.stdout[-3000:], p.stderr[-3000:])
    sys.exit(f"check_results_fresh: vf2d exited {p.returncode}")
fresh = json.loads((scratch / "run/summary.json").read_text())
committed = json.loads((results / "summary.json").read_text())
diff = differences(committed, fresh)
for d in diff:
    print(f"FAIL {d}")
# Negative control: one figure changed in a copy of the committed summary must be seen.
planted = dict(committed, min_clearance_m=(committed.get("min_clearance_m") or 0.0) + 0.001)
control = differences(planted, fresh)
print(f"{'ok  ' if any('min_clearance_m' in c for c in control) else 'FAIL'} negative control: a changed figure is seen")
if diff:
    print("the main job's behaviour changed: run tools/scripts/refresh-results.sh main-job, check the new figures, "
          "commit the results with the README")
sys.exit(1 if diff or not any("min_clearance_m" in c for c in control) else 0)
