#!/usr/bin/env python3
"""vf2ctl kin fk: JSON shape and the hand-worked blasting-spot position of the zero pose (core/README.md)."""
import json, math, subprocess, sys

vf2ctl, config = sys.argv[1], sys.argv[2]
out = subprocess.run([vf2ctl, "kin", "fk", "--config", config, "0", "0", "0", "0", "0", "0", "100"],
                     check=True, capture_output=True, text=True).stdout
doc = json.loads(out)
assert len(doc["frames"]) == 14, len(doc["frames"])
s, c = math.sin(math.radians(110)), math.cos(math.radians(110))
want = (807.0 + 197.0 * s, 0.0, 693.0 - 197.0 * c)
got = doc["end_effector"]["position_mm"]
assert all(abs(a - b) < 1e-3 for a, b in zip(got, want)), (got, want)
assert doc["within_limits"] is True
# Out of limits is reported, not refused.
doc = json.loads(subprocess.run([vf2ctl, "kin", "fk", "--config", config, "0", "0", "0", "0", "0", "0", "600"],
                                check=True, capture_output=True, text=True).stdout)
assert doc["within_limits"] is False
for f in doc["frames"]:
    R = f["rotation"]
    for i in range(3):
        assert abs(sum(R[i][k] ** 2 for k in range(3)) - 1.0) < 1e-6
print("ok")
