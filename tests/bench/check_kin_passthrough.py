#!/usr/bin/env python3
"""CTest: `vf2bench kin` hands the arguments CLI11 does not know to Google Benchmark: with
--benchmark_format=json and --benchmark_filter=ForwardKinematics13 the output is Google Benchmark's JSON
with exactly that one benchmark (and without a filter, only the kin family). No time is checked.

Usage: check_kin_passthrough.py VF2BENCH
"""
import json
import subprocess
import sys


def run(*extra):
    p = subprocess.run([sys.argv[1], "kin", "--benchmark_min_time=0.001", "--benchmark_format=json", *extra],
                       capture_output=True, text=True)
    assert p.returncode == 0, (p.returncode, p.stdout, p.stderr)
    return [b["name"] for b in json.loads(p.stdout)["benchmarks"]]


assert run("--benchmark_filter=ForwardKinematics13") == ["BM_Kin_ForwardKinematics13"]
assert run() == ["BM_Kin_ForwardKinematics13", "BM_Kin_FkPlus13Jacobians"], run()
print("ok")
