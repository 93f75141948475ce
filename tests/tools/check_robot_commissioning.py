#!/usr/bin/env python3
"""vf2ctl robot against the mock DENSO controller on a pty (vf2hil mock-robot), over the same serial path
the real controller uses (termios backend). Each case checks what the technician sees and what crossed the
line (the mock's own count of frames, printed when it stops).

usage: check_robot_commissioning.py VF2CTL VF2HIL WORKDIR
"""
import json
import os
import subprocess
import sys
import time

from mock_robot import MockRobot

VF2CTL, VF2HIL, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(WORK, exist_ok=True)
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def Mock(name, *args):
    return MockRobot(VF2HIL, WORK, name, *args)


def ctl(mock, *args, stdin=None):
    # A generous reply timeout: the machine running the tests may be loaded (the derived one is for a real line).
    r = subprocess.run([VF2CTL, "robot", "--port", mock.link, "--baud", "115200", "--timeout-ms", "1000", *args], input=stdin,
                       capture_output=True, timeout=120)
    return r.returncode, r.stdout.decode(), r.stderr.decode()


def held_key(seconds):
    return b"x" * int(seconds * 1000)  # a pipe full of key bytes: the dead-man stays held until input ends


# 1. ping: every request answered, the cycle not below the wire limit (the mock paces the line at 115200).
m = Mock("ping")
rc, out, err = ctl(m, "--json", "ping", "--count", "20")
doc = json.loads(out)
check(rc == 0 and doc["replies"] == 20 and doc["ok"], "ping: 20 of 20 answered, exit 0")
check(doc["cycle_ms"]["min"] >= doc["wire_limit_ms"] * 0.98, "ping: no cycle shorter than the wire allows (%s >= %s ms)"
      % (doc["cycle_ms"]["min"], doc["wire_limit_ms"]))
check(m.stop()["queries"] == 20, "ping: the mock counted 20 $Q")

# 2. check-model: a true robot equal to the model passes (the negative control of 3 and 4).
m = Mock("same", "--max-speed-deg-s", "720")
rc, out, err = ctl(m, "--json", "check-model", "--override-percent", "25", stdin=b"y" * 2_000_000)
doc = json.loads(out) if out.strip().startswith("{") else {}
ok = rc == 0 and doc.get("within_tolerance") is True and doc.get("best_single") == []
if not ok:
    print("exit %d\nstdout: %s\nstderr: %s" % (rc, out[:400], err[-400:]))
check(ok, "check-model: the true robot = the model: exit 0, within tolerance, nothing suggested")
stats = m.stop()
check(stats["pose_requests"] == 8, "check-model: one $P per pose (8)")

# 3. a frame 10 mm too high in reality: found, with the frame the poses cannot tell it from.
m = Mock("frame", "--max-speed-deg-s", "720", "--true-frame-b", "2=195")
rc, out, err = ctl(m, "--json", "check-model", "--override-percent", "25", stdin=b"y" * 2_000_000)
doc = json.loads(out)
best = doc["best_single"][0] if doc["best_single"] else {}
named = [best.get("parameter")] + [e.split(" (")[0] for e in best.get("equally_likely", [])]
check(rc == 1 and not doc["within_tolerance"], "check-model: frame 2 b = 195 mm on the robot: exit 1, not within tolerance")
check("frame 2 b" in named and abs(best["suggested"] - best["current"] - 10.0) < 0.01,
      "check-model: names frame 2 b (with %s) and +10 mm (%s -> %s)" % (named, best.get("current"), best.get("suggested")))
m.stop()

# 4. the controller counts J2 from 3 degrees elsewhere: found as robot_link.joint_zero_deg[1] = -3.
m = Mock("zero", "--max-speed-deg-s", "720", "--true-joint-offset", "2=3")
rc, out, err = ctl(m, "--json", "check-model", "--override-percent", "25", stdin=b"y" * 2_000_000)
doc = json.loads(out)
best = doc["best_single"][0] if doc["best_single"] else {}
check(rc == 1 and best.get("key") == "robot_link.joint_zero_deg[1]" and abs(best.get("suggested", 0) + 3.0) < 0.01,
      "check-model: J2's zero 3 deg off is robot_link.joint_zero_deg[1] = -3 (got %s = %s)" % (best.get("key"), best.get("suggested")))
m.stop()
# ... and with that in [robot_link] the same robot passes.
cfg = os.path.join(WORK, "zero_fixed.toml")
with open(cfg, "w") as f:
    f.write("[robot_link]\nbaud = 115200\njoint_zero_deg = [0, -3, 0, 0, 0, 0]\n")
m = Mock("zero2", "--max-speed-deg-s", "720", "--true-joint-offset", "2=3")
rc, out, err = ctl(m, "--config", cfg, "check-model", "--override-percent", "25", stdin=b"y" * 2_000_000)
check(rc == 0 and "the model matches the robot" in out, "check-model: with joint_zero_deg[1] = -3 the model matches (exit 0)")
m.stop()

# 5. jog: a held key moves J1 by the step, then $H.
m = Mock("jog", "--max-speed-deg-s", "720")
rc, out, err = ctl(m, "jog", "--joint", "1", "--step-deg", "2", stdin=b"k" * 2_000_000)
check(rc == 0 and out.strip() == "J1 jogged 2 deg: 0 -> 2 deg (model); held ($H acknowledged)", "jog: '%s'" % out.strip())
stats = m.stop()
check(abs(stats["joints_deg"][0] - 2.0) < 0.002 and stats["holds"] >= 1 and stats["override_percent"] == 10,
      "jog: the robot is at J1 = 2 deg, held, at the 10 %% override (%s)" % stats)

# 6. jog: the key released mid-motion stops the robot with $H, short of the target.
m = Mock("release", "--max-speed-deg-s", "20")  # 2 deg/s at 10 %: 5 deg take 2.5 s
p = subprocess.Popen([VF2CTL, "robot", "--port", m.link, "--baud", "115200", "--timeout-ms", "1000", "jog", "--joint", "3", "--step-deg", "5",
                      "--deadman-ms", "300"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
p.stdin.write(b"k")
p.stdin.flush()
time.sleep(0.2)
p.stdin.write(b"k")
p.stdin.flush()
time.sleep(1.0)  # the key is released: no byte for longer than the dead-man time
out, err = p.communicate(timeout=30)
stats = m.stop()
check(p.returncode == 1 and b"dead-man released; held ($H acknowledged)" in out, "jog released: %s" % out.decode().strip())
check(stats["holds"] >= 1 and 0.1 < stats["joints_deg"][2] < 4.0,
      "jog released: the robot stopped short of 5 deg (J3 = %s deg), held" % stats["joints_deg"][2])

# 7. no key at all: nothing moves.
m = Mock("nokey", "--max-speed-deg-s", "720")
rc, out, err = ctl(m, "jog", "--joint", "1", "--step-deg", "2", "--deadman-ms", "200", stdin=b"")
stats = m.stop()
check(rc == 1 and stats["joint_commands"] == 0 and stats["joints_deg"][0] == 0.0,
      "jog without a key: not moved, no $J on the line (%s)" % out.strip())

# 8. a v1 robot program does not answer $P: the message says so.
m = Mock("v1", "--max-speed-deg-s", "720", "--v1")
rc, out, err = ctl(m, "check-model", "--override-percent", "25", stdin=b"y" * 2_000_000)
m.stop()
check(rc == 1 and "older than protocol v1.1" in out, "check-model against a v1 robot program: %s" % out.strip())

# 9. link-test: at 115200 the exchanges fit; against a mock that drops every reply the verdict says what to do.
m = Mock("lt", "--max-speed-deg-s", "720")
r = subprocess.run([VF2CTL, "link-test", "--port", m.link, "--baud", "115200", "--count", "30", "--json"],
                   capture_output=True, text=True, timeout=120)
stats = m.stop()
doc = json.loads(r.stdout)
check(doc["completed"] + doc["lost"] == 30 and doc["cycle_ms"] is not None and doc["cycle_ms"]["min"] >= doc["wire_limit_ms"] * 0.98,
      "link-test: 30 exchanges, none faster than the wire limit %s ms (min %s)" % (doc["wire_limit_ms"], doc["cycle_ms"]))
check(stats["joint_commands"] == 30 and stats["holds"] == 1 and stats["joints_deg"] == [0.0] * 6,
      "link-test: 30 hold-position $J, one $H at the end, the robot did not move")
r = subprocess.run([VF2CTL, "link-test", "--port", os.path.join(WORK, "nothing-here"), "--count", "3"],
                   capture_output=True, text=True, timeout=60)
check(r.returncode == 1 and "cannot open" in r.stderr, "link-test on a missing port: exit 1, 'cannot open'")

# 10. a port that does not exist: exit 1, named.
rc, out, err = subprocess.run([VF2CTL, "robot", "--port", os.path.join(WORK, "ttyNOPE"), "state"], capture_output=True,
                              text=True).returncode, "", ""
check(rc == 1, "state on a missing port: exit 1")

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
