#!/usr/bin/env python3
"""CTest: `vf2bench link --no-realtime --no-cpu --quick --json`, the deterministic lockstep part.

Usage: check_link_lockstep.py VF2BENCH

The limits are checked against wire time + response time worked by hand (8N1: 10 bits per byte;
$J 66 bytes, $Q 12, $S 71; response 2.7 ms):
  open loop   115,200:  660 bits / 115200 = 5.729167 ms + 2.7 =  8.429167 ms
  closed loop 115,200: 1490 bits / 115200 = 12.934028 ms + 2.7 = 15.634028 ms
  open loop    38,400:  660 bits / 38400 = 17.187500 ms + 2.7 = 19.887500 ms
  closed loop  38,400: 1490 bits / 38400 = 38.802083 ms + 2.7 = 41.502083 ms
and the lockstep cycle (simulated time, not a timing of this machine) must equal its limit up to the
20 us step on each end of the exchange, be the same every cycle, and come with no link errors.
"""
import json
import subprocess
import sys

LIMITS_MS = {
    ("open_loop", 115200): 8.429167,
    ("closed_loop", 115200): 15.634028,
    ("open_loop", 38400): 19.8875,
    ("closed_loop", 38400): 41.502083,
}
STEP_MS = 0.020


def main():
    out = subprocess.run([sys.argv[1], "link", "--no-realtime", "--no-cpu", "--quick", "--json"],
                         check=True, capture_output=True, text=True).stdout
    doc = json.loads(out)
    runs = doc["results"]["lockstep"]
    seen = set()
    ok = True
    for r in runs:
        key = (r["mode"], r["baud"])
        seen.add(key)
        c = r["cycle"]
        problems = []
        if abs(r["limit_ms"] - LIMITS_MS[key]) > 0.000002:
            problems.append(f"limit {r['limit_ms']} ms, hand-worked {LIMITS_MS[key]} ms")
        if c["n"] != 100:
            problems.append(f"{c['n']} cycles, expected 100 (--quick)")
        if not (r["limit_ms"] - 0.001 <= c["mean_ms"] <= r["limit_ms"] + 2 * STEP_MS):
            problems.append(f"mean {c['mean_ms']} ms not within [limit, limit + 2 steps]")
        if c["min_ms"] != c["max_ms"]:
            problems.append(f"cycles differ ({c['min_ms']} .. {c['max_ms']} ms): lockstep is deterministic")
        for k in ("reply_timeouts", "send_overruns", "checksum_errors", "robot_parse_errors"):
            if r[k] != 0:
                problems.append(f"{k} = {r[k]}")
        if "error" in r:
            problems.append(r["error"])
        for p in problems:
            print(f"FAIL {key}: {p}")
        ok = ok and not problems
    if seen != set(LIMITS_MS):
        print(f"FAIL: cases {sorted(seen)}")
        ok = False
    if doc["results"]["realtime"] != [] or doc["results"]["cpu"] != []:
        print("FAIL: --no-realtime / --no-cpu still ran them")
        ok = False
    if len(doc["targets"]) != 4 or not all(t["met"] for t in doc["targets"]):
        print(f"FAIL: lockstep targets {doc['targets']}")
        ok = False
    print("check_link_lockstep: " + ("OK" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
