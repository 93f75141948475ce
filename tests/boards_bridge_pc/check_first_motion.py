#!/usr/bin/env python3
"""First motion on the bridge_pc board with every device mocked in another process (issue 19).

vf2d --board bridge_pc runs (the daemon, not --check) on a copy of config/bridge_pc.toml with the site's first-run
override (`[robot_link] speed_override_percent = 10`), the robot link on `vf2hil mock-robot`'s pty, the safety node
on a socketpair (`vf2hil mock-safety-node --fd 4`, its enable switch held) and the Falcon on another
(`vf2hil mock-falcon --fd 5`: homed, the dead-man button held, the grip moved by a scripted motion). The operator's
requests go the way the guide gives them: `vf2ctl session --url … teleop`, then `… stop` (the viewer port's
POST /api/request/<name>, what the operator's page uses too).

Measured on the wires, in the mocks' clocks (their exit reports), not inside vf2d:
  * the mock robot: joint commands arrived, the arm moved (its largest joint excursion), only after Teleop was
    granted, with the 10 % override received (`$V`) and its peak joint speed within 10 % of its 100 % speed;
    after the stop it holds (`$H`);
  * the mock Falcon: non-zero force commands arrived only after Teleop was granted;
  * the mock safety node: RPDO1 drive enable on, then off after the stop.
Negative controls: the same run with the dead-man button never pressed — `vf2ctl session teleop` is refused and
says the dead-man is not held, the robot receives no motion (excursion 0, no first-motion time) and the Falcon no
force; and the same first motion at 100 % override — the peak joint speed then exceeds the 10 % criterion.

usage: check_first_motion.py VF2D VF2CTL VF2HIL VF2MAP CONFIG_DIR WORKDIR [--unit SYSTEMD_UNIT]
"""
import json
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time

args = sys.argv[1:]
UNIT = None
if "--unit" in args:
    i = args.index("--unit")
    UNIT = args[i + 1]
    del args[i:i + 2]
VF2D, VF2CTL, VF2HIL, VF2MAP, CONFIG_DIR, WORK = (os.path.abspath(a) for a in args[:6])
os.makedirs(WORK, exist_ok=True)
failures = []
MAX_SPEED_DEG_S = 60.0  # the mock robot's joint speed at 100 % override (every joint)
OVERRIDE = 10.0


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)
    return cond


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def site_config(pty, port, override):
    """The site's configuration for the mocks: the guide's substitutions (docs/commissioning.md, its table)."""
    with open(os.path.join(CONFIG_DIR, "bridge_pc.toml"), encoding="utf-8") as f:
        text = f.read()
    subs = [
        (r'(?m)^port = "/dev/ttyUSB0".*$', 'port = "%s"' % pty),
        (r'(?m)^baud = 38400.*$', "baud = 115200"),
        (r'(?m)^reply_timeout_ms = 0 .*$', "reply_timeout_ms = 200"),  # this machine is loaded
        (r'(?m)^speed_override_percent = .*$', "speed_override_percent = %g" % override),  # the first run's override
        (r'(?m)^interface = "can0".*$', 'interface = "fd:4"'),
        (r'(?m)^\[falcon\]$', '[falcon]\ndevice = "fd:5"'),
        # This machine is shared and not real time (no SCHED_FIFO for the mocks, 2 cores for everyone): the
        # deadlines that guard a dedicated PC's 1 ms loop are widened so that scheduling delays of the mocks'
        # processes are not read as a lost device or an e-stop (docs/commissioning.md, "How this guide is tested").
        (r'(?m)^lost_timeout_ms = 2 .*$', "lost_timeout_ms = 100"),
        (r'(?m)^node_heartbeat_timeout_ms = 30 .*$', "node_heartbeat_timeout_ms = 250"),
        (r'(?m)^tpdo_stale_timeout_ms = 30 .*$', "tpdo_stale_timeout_ms = 250"),
        (r'(?m)^overrun_budget_per_s = 5 .*$', "overrun_budget_per_s = 1000"),
    ]
    for pattern, repl in subs:
        text, n = re.subn(pattern, repl, text, count=1)
        if not check(n == 1, "site copy: '%s' replaced" % repl.splitlines()[-1]):
            pass
    text += '\n[viewer]\nport = %d\n' % port
    return text


def daemon_argv(config, map_file, tel):
    """vf2d as the packaged unit starts it (its ExecStart line) when --unit is given, with the bench's
    substitutions: the unsigned copy instead of the signed store, the map and the telemetry folder here."""
    argv = [VF2D, "--board", "bridge_pc", "--store", "/var/lib/vf2/store"]
    if UNIT:
        with open(UNIT, encoding="utf-8") as f:
            m = re.search(r"(?m)^ExecStart=(.*)$", f.read())
        check(m is not None, "the unit %s has an ExecStart line" % UNIT)
        argv = shlex.split(m.group(1))
        check(argv[0] == "/usr/bin/vf2d" and argv[1:3] == ["--board", "bridge_pc"],
              "the unit starts /usr/bin/vf2d --board bridge_pc (%s)" % m.group(1))
        argv[0] = VF2D
    i = argv.index("--store")
    argv[i:i + 2] = ["--config", config, "--dev-unsigned-config"]
    return argv + ["--map", map_file, "--telemetry-dir", tel, "--no-status"]


def session(port, request, timeout_s=8):
    r = subprocess.run([VF2CTL, "session", "--url", "http://127.0.0.1:%d/" % port, "--timeout-s", str(timeout_s), request],
                       capture_output=True, text=True, timeout=timeout_s + 30)
    return r.returncode, (r.stdout + r.stderr).strip()


def as_hardware(pid, what, priority=60):
    """The mocks stand for devices with their own clocks: on a machine that allows it they run SCHED_FIFO (60, the
    Falcon's 1 kHz exchange 70; below vf2d's control thread at 80), so a loaded build machine does not starve them into a "lost" device. vf2d itself
    is started before this and keeps its own scheduling (its threads are not the mocks')."""
    try:
        os.sched_setscheduler(pid, os.SCHED_FIFO, os.sched_param(priority))
        return True
    except (PermissionError, OSError) as e:
        print("note: %s stays SCHED_OTHER (%s)" % (what, e))
        return False


def run_once(name, deadman, override=OVERRIDE):
    w = os.path.join(WORK, name)
    os.makedirs(w, exist_ok=True)
    pty = os.path.join(w, "ttyRC5")
    if os.path.islink(pty):
        os.unlink(pty)
    port = free_port()
    config = os.path.join(w, "site-first-motion.toml")
    with open(config, "w", encoding="utf-8") as f:
        f.write(site_config(pty, port, override))
    map_file = os.path.join(w, "bridge.vf2map")
    subprocess.run([VF2MAP, "gen", "--points", "20000", "--force", "-o", map_file], check=True, capture_output=True)
    robot_t0 = time.monotonic()
    robot = subprocess.Popen([VF2HIL, "mock-robot", "--link", pty, "--baud", "115200", "--seconds", "120",
                              "--max-speed-deg-s", str(MAX_SPEED_DEG_S)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    for _ in range(200):
        if os.path.islink(pty):
            break
        time.sleep(0.05)
    # The operator's hands on the Falcon: homed at 0.5 s, the dead-man (button 1) held from 1 s, then a gentle
    # motion of the grip (±20 mm, device frame) from 3 s; the enable switch on the safety node held from 0.5 s.
    hands = ["--home-at", "0.5"] + (["--press", "1@1.0-100"] if deadman else []) + [
        "--move", "20,0,0@3-4.5", "--move=-20,0,0@5-7", "--move", "0,0,0@7.5-8.5"]
    mocks_t0 = time.monotonic()
    daemon = subprocess.Popen([VF2HIL, "mock-safety-node", "--fd", "4", "--enable-at", "0.5",
                               VF2HIL, "mock-falcon", "--fd", "5", "--running"] + hands + daemon_argv(config, map_file, os.path.join(w, "tel")),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    as_hardware(robot.pid, "the mock robot")
    as_hardware(daemon.pid, "the mock safety node")
    for _ in range(50):
        kids = subprocess.run(["pgrep", "-P", str(daemon.pid)], capture_output=True, text=True).stdout.split()
        if kids:
            as_hardware(int(kids[0]), "the mock Falcon", 70)
            break
        time.sleep(0.02)
    result = {"granted": None, "robot": {}, "falcon": "", "node": "", "log": ""}
    try:
        state = ""
        for _ in range(100):  # the daemon up, the node's heartbeat seen
            rc, state = session(port, "state", 2)
            if rc == 0 and "node heartbeat yes" in state:
                break
            time.sleep(0.1)
        if deadman:
            # The endpoint's refusals: another page in the operator's browser (its Origin) and an unknown request.
            import http.client
            for path, headers, want, what in [
                    ("/api/request/teleop", {"Origin": "http://elsewhere.example"}, 403, "a cross-site POST (another page's Origin)"),
                    ("/api/request/jump", {}, 404, "an unknown request"),
                    ("/index.html", {}, 405, "a POST anywhere else (the viewer stays read-only)")]:
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
                c.request("POST", path, headers=headers)
                resp = c.getresponse()
                body = resp.read().decode(errors="replace").strip()
                check(resp.status == want, "%s is refused: %d %s" % (what, resp.status, body))
                c.close()
        # Nothing arms by itself: the stop latched at power-up needs the operator's reset (the guide's first command).
        rc, out = session(port, "reset")
        print("  $ vf2ctl session --url … reset\n  " + out)
        for _ in range(150):  # → Configured → Homing → Ready: the Falcon homed, the robot link healthy; the
            rc, state = session(port, "state", 2)  # operator's hands on the dead-man (from 1 s), settled by 2 s
            if rc == 0 and state.startswith("state Ready") and time.monotonic() - mocks_t0 > 2.0 and \
                    (not deadman or "dead-man held yes" in state):
                break
            time.sleep(0.1)
        check(state.startswith("state Ready"), "%s: reset, then the daemon reaches Ready before any other request (%s)" % (name, state))
        # The technician's command (docs/commissioning.md §7).
        rc, out = session(port, "teleop", 8 if deadman else 3)
        granted_at = time.monotonic()
        print("  $ vf2ctl session --url … teleop\n  " + out)
        result["granted"] = rc == 0 and "-> Teleop" in out
        result["teleop_out"] = out
        result["granted_mock_s"] = granted_at - mocks_t0  # an upper bound of the grant, in the mocks' clocks
        result["granted_robot_s"] = granted_at - robot_t0
        # The grip's motion (3–8.5 s). A Hold meanwhile is the operator's to end, as the guide says: `resume` (a stale
        # command: no fresh Falcon sample for 20 ms), or `reset` + `teleop` after a lost Falcon (it must be re-homed).
        # On this shared machine the mocks' processes are not always scheduled in time; each such Hold is counted.
        result["holds_resumed"] = 0
        while deadman and result["granted"] and time.monotonic() < mocks_t0 + 9.0:
            rc, st = session(port, "state", 2)
            if st.startswith("state Hold") or st.startswith("state Ready"):
                print("  operator after a hold: " + st[:80])
                result["holds_resumed"] += 1
                if st.startswith("state Hold") and session(port, "resume", 1)[0] == 0:
                    continue
                session(port, "reset", 2)
                session(port, "teleop", 2)
            time.sleep(0.1)
        time.sleep(max(0.0, mocks_t0 + 9.0 - time.monotonic()))
        rc, out = session(port, "state", 2)
        print("  before the stop: " + out)
        result["before_stop"] = out
        rc, out = session(port, "stop")
        print("  $ vf2ctl session --url … stop\n  " + out)
        result["stopped"] = rc == 0 and "EStopLatched" in out
        result["stop_robot_s"] = time.monotonic() - robot_t0
        result["stop_mock_s"] = time.monotonic() - mocks_t0
        time.sleep(0.5)
    finally:
        # vf2d is the mocks' grandchild: SIGTERM to vf2d itself (a category 1 stop); the mocks end with it and report.
        def children(pid):
            return [int(p) for p in subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()]
        for falcon_pid in children(daemon.pid):  # mock-safety-node → mock-falcon → vf2d
            for vf2d_pid in children(falcon_pid):
                try:
                    os.kill(vf2d_pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
        try:
            out, err = daemon.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            daemon.kill()
            out, err = daemon.communicate()
        robot.send_signal(signal.SIGTERM)
        rout, _ = robot.communicate(timeout=30)
    result["rc"] = daemon.returncode
    if failures:
        print("---- %s: the mocks' and vf2d's output\n%s\n----" % (name, (out + err).replace("\r", "\n")[-4000:]))
    result["log"] = (out + err).replace("\r", "\n")
    lost = result["log"].count("Falcon: not ready")
    print("note: %s: the Falcon was reported not ready %d time(s) after start (a scheduling gap of the mocks' processes)"
          % (name, lost))
    try:
        result["robot"] = json.loads(rout)
    except json.JSONDecodeError:
        check(False, "%s: the mock robot's report is JSON: %r" % (name, rout[-300:]))
    result["falcon"] = next((l for l in err.splitlines() if l.startswith("vf2hil mock-falcon: force:")), "")
    result["node"] = next((l for l in err.splitlines() if l.startswith("vf2hil mock-safety-node: RPDO1")), "")
    return result


def first_force_s(line):
    m = re.search(r"first non-zero force command at ([0-9.]+) s, peak ([0-9.]+) N", line)
    return (float(m.group(1)), float(m.group(2))) if m else (None, 0.0)


# --- the first motion ---------------------------------------------------------------------------------------------
r = run_once("deadman-held", deadman=True)
rob = r["robot"]
log = r["log"]
check(r["granted"], "vf2ctl session teleop: Ready -> Teleop (%s)" % r.get("teleop_out"))
check("operator request: teleop (in state Ready)" in log and "state Ready -> Teleop" in log,
      "the daemon's log names the request and the state change")
check(rob.get("override_percent") == OVERRIDE, "the robot received the %g %% override on its wire: %s %%" % (OVERRIDE, rob.get("override_percent")))
check(rob.get("joint_commands", 0) >= 10, "the robot received joint commands: %s" % rob.get("joint_commands"))
check(rob.get("moved_deg_max", 0) >= 1.0, "the arm moved: largest joint excursion %s deg (>= 1)" % rob.get("moved_deg_max"))
fm = rob.get("first_motion_s")
check(fm is not None and fm >= r["granted_robot_s"] - 1.0,
      "it first moved after Teleop was asked for: %s s (the grant answered by %.2f s, robot clock; 1 s for the request's own wait)"
      % (fm, r["granted_robot_s"]))
limit = MAX_SPEED_DEG_S * OVERRIDE / 100.0
peak = rob.get("peak_joint_speed_deg_s", 0)
check(0 < peak <= limit * 1.05,
      "peak joint speed %s deg/s (J%s) within the 10 %% override's %.1f deg/s (+5 %% for the 50 ms window)" % (peak, rob.get("peak_joint"), limit))
ff, fpeak = first_force_s(r["falcon"])
check(ff is not None and fpeak > 0 and ff >= r["granted_mock_s"] - 1.0,
      "the Falcon received non-zero forces, only once in Teleop: %s" % r["falcon"])
check(r.get("stopped"), "vf2ctl session stop: a category 1 stop, then EStopLatched")
check(rob.get("holding") is True and rob.get("holds", 0) >= 1, "after the stop the robot holds ($H on its wire): holds %s, holding %s"
      % (rob.get("holds"), rob.get("holding")))
edges = re.findall(r"(on|off)@([0-9.]+)", r["node"].split("; blast valve")[0])
check(len(edges) >= 2 and edges[-1][0] == "off" and edges[-2][0] == "on" and float(edges[-1][1]) >= r["stop_mock_s"] - 2.0,
      "the safety node saw drive enable on, then off after the stop (asked by %.2f s, node clock): %s" % (r["stop_mock_s"], r["node"]))
check(r["rc"] == 0, "vf2d stopped in order on SIGTERM (exit %s)" % r["rc"])
print("the mock robot's report: %s" % json.dumps(rob))
print("note: the operator ended %d hold(s) during the motion (resume, or reset + teleop after a lost Falcon)" % r.get("holds_resumed", 0))
print("measured: moved %s deg, peak %s deg/s of %.1f allowed, %s joint commands; %s"
      % (rob.get("moved_deg_max"), peak, limit, rob.get("joint_commands"), r["falcon"]))

# --- negative control: the dead-man never pressed -------------------------------------------------------------------
n = run_once("deadman-released", deadman=False)
nrob = n["robot"]
check(not n["granted"] and "NOT granted" in n.get("teleop_out", "") and "dead-man held no" in n.get("teleop_out", ""),
      "negative control: teleop refused, naming the dead-man (%s)" % n.get("teleop_out"))
check(nrob.get("moved_deg_max", -1) == 0.0 and nrob.get("first_motion_s", 0) is None,
      "negative control: the robot received no motion (excursion %s deg, first motion %s)" % (nrob.get("moved_deg_max"), nrob.get("first_motion_s")))
check("no non-zero force command received" in n["falcon"], "negative control: the Falcon received no force (%s)" % n["falcon"])
# The control must be able to fail the positive criteria: it would have failed these.
check(not (nrob.get("moved_deg_max", 0) >= 1.0), "negative control fails the motion criterion")

# --- negative control of the speed criterion: the same first motion at the shipped 100 % -------------------------
f = run_once("override-100", deadman=True, override=100.0)
frob = f["robot"]
fpeak = frob.get("peak_joint_speed_deg_s", 0)
check(frob.get("override_percent") == 100.0 and fpeak > limit * 1.05,
      "speed negative control: at 100 %% override the peak joint speed %s deg/s exceeds the 10 %% criterion's %.1f deg/s "
      "(the criterion can fail)" % (fpeak, limit * 1.05))

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
