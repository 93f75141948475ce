#!/usr/bin/env python3
"""vf2ctl estop against the mock safety-I/O node (vf2hil mock-safety-node) over a socketpair carrying the
frames a CAN_RAW socket carries (this machine has no SocketCAN). The press-test figure must be able to fail:
a stand-in controller that reacts 60 ms late is measured as such and refused.

usage: check_estop_commissioning.py VF2CTL VF2HIL
"""
import json
import subprocess
import sys

VF2CTL, VF2HIL = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(mock_args, estop_args):
    r = subprocess.run([VF2HIL, "mock-safety-node", *mock_args, VF2CTL, "estop", "--interface", "fd:3", "--json", *estop_args],
                       capture_output=True, text=True, timeout=60)
    try:
        return r.returncode, json.loads(r.stdout)
    except json.JSONDecodeError:
        print("stdout:", r.stdout, "stderr:", r.stderr)
        return r.returncode, {}


rc, d = run(["--with-controller"], ["--seconds", "1", "watch"])
check(rc == 0 and d["heartbeats"] >= 50 and 5.0 <= d["heartbeat_period_ms"] <= 20.0,
      "watch: heartbeats every ~10 ms (%s in 1 s, period %s ms)" % (d.get("heartbeats"), d.get("heartbeat_period_ms")))
check(d.get("nmt_state") == "operational" and d.get("inputs") == {"estop_chain_closed": True, "enable_switch": False},
      "watch: node operational, e-stop chain closed (%s, %s)" % (d.get("nmt_state"), d.get("inputs")))
check(d.get("outputs_requested") == {"drive_enable": True, "blast_valve_enable": True}, "watch: the controller's RPDO1 seen")

rc, d = run(["--with-controller", "--node-id", "16"], ["--node-id", "17", "--seconds", "0.5", "watch"])
check(rc == 1 and d.get("heartbeats") == 0 and d.get("heartbeat_period_ms") is None,
      "watch for another node id: no heartbeat, exit 1, period null (not 0)")

rc, d = run(["--with-controller", "--press-at", "0.5"], ["--seconds", "3", "press-test"])
check(rc == 0 and d["press_seen"] and d["outputs_off_ms"] is not None and d["outputs_off_ms"] <= 20.0,
      "press-test: outputs off %s ms after the press (bound 20)" % d.get("outputs_off_ms"))

rc, d = run(["--with-controller", "--press-at", "0.5", "--controller-delay-ms", "60"], ["--seconds", "3", "press-test"])
check(rc == 1 and d["outputs_off_ms"] is not None and 55.0 <= d["outputs_off_ms"] <= 200.0,
      "press-test, negative control: a controller 60 ms late is measured late (%s ms) and refused" % d.get("outputs_off_ms"))

# No controller on the bus: nobody starts the node (NMT), so it sends no TPDO1 and the press cannot be seen.
rc, d = run(["--press-at", "0.3"], ["--seconds", "2", "press-test"])
check(rc == 1 and not d["press_seen"] and d["outputs_off_ms"] is None and "nothing measured" in d["verdict"],
      "press-test with no controller on the bus: the node stays pre-operational, 'nothing measured', null, exit 1")

rc, d = run(["--with-controller"], ["--seconds", "0.5", "press-test"])
check(rc == 1 and not d["press_seen"] and d["outputs_off_ms"] is None, "press-test with no press: exit 1, nothing measured")

r = subprocess.run([VF2CTL, "estop", "--interface", "vf2nope0", "watch"], capture_output=True, text=True, timeout=30)
check(r.returncode == 1 and "cannot open vf2nope0" in r.stderr, "estop on an interface that does not exist: exit 1, named")

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
