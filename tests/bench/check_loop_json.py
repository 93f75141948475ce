#!/usr/bin/env python3
"""CTest: `vf2bench loop --seconds 1 --no-cyclictest --json`: one JSON document of the documented shape,
{"ours": {p50_us, p99_us, p999_us, max_us, overruns}, "cyclictest": null, "ratio_p999": null}.
Latencies are only checked to be ordered numbers (never against a limit: the machine is shared).

Usage: check_loop_json.py VF2BENCH
"""
import json
import subprocess
import sys

p = subprocess.run([sys.argv[1], "loop", "--seconds", "1", "--no-cyclictest", "--json"], capture_output=True, text=True)
assert p.returncode == 0, (p.returncode, p.stdout, p.stderr)
d = json.loads(p.stdout)
assert list(d) == ["ours", "cyclictest", "ratio_p999"], d
assert d["cyclictest"] is None and d["ratio_p999"] is None, d
ours = d["ours"]
assert list(ours) == ["p50_us", "p99_us", "p999_us", "max_us", "overruns"], ours
assert 0 <= ours["p50_us"] <= ours["p99_us"] <= ours["p999_us"] <= ours["max_us"], ours
assert isinstance(ours["overruns"], int) and ours["overruns"] >= 0, ours
assert "skipped (--no-cyclictest)" in p.stderr, p.stderr
print("ok")
