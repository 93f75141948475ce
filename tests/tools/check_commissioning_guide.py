#!/usr/bin/env python3
"""Walks docs/commissioning.md: every `$ ` line of its console blocks, in order, against the mocks; each must
exit 0 and print every expected line shown under it (`…` matches anything). The substitutions (site device →
mock) are the guide's own table "How this guide is tested"; a command this script has no rule for FAILS, so the
guide cannot gain an unchecked step.

usage: check_commissioning_guide.py VF2CTL VF2HIL VF2D GUIDE CONFIG_DIR WORKDIR VERSION VF2MAP
"""
import atexit
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import time

VF2CTL, VF2HIL, VF2D, GUIDE, CONFIG_DIR, WORK = (os.path.abspath(a) for a in sys.argv[1:7])
VERSION = sys.argv[7]
VF2MAP = os.path.abspath(sys.argv[8])
# The packaged unit (what `systemctl enable --now vf2d` starts): its ExecStart line is the daemon's command here.
UNIT = os.path.join(os.path.dirname(GUIDE), "..", "boards", "bridge_pc", "systemd", "vf2d.service")
os.makedirs(WORK, exist_ok=True)
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


# --- the guide's commands and expected lines -------------------------------------------------------------
steps = []  # (command, [expected lines])
in_block = False
for line in open(GUIDE, encoding="utf-8"):
    line = line.rstrip("\n")
    if line.startswith("```"):
        in_block = line.strip() == "```console"
        continue
    if not in_block:
        continue
    if line.startswith("$ "):
        steps.append((line[2:], []))
    elif line.strip() and steps:
        steps[-1][1].append(line)
check(len(steps) >= 20, "the guide has %d commands" % len(steps))

# --- the mocks ------------------------------------------------------------------------------------------
image = os.path.join(WORK, "falcon_firmware.bin")
with open(image, "wb") as f:
    f.write(bytes((i * 131 + 7) & 0xFF for i in range(2048)))
pty = os.path.join(WORK, "ttyRC5")
if os.path.islink(pty):
    os.unlink(pty)
robot = subprocess.Popen([VF2HIL, "mock-robot", "--link", pty, "--baud", "115200", "--seconds", "900", "--max-speed-deg-s", "720"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
atexit.register(lambda: robot.poll() is None and robot.kill())
for _ in range(200):
    if os.path.islink(pty):
        break
    time.sleep(0.05)
site = os.path.join(WORK, "site.toml")
with open(os.path.join(CONFIG_DIR, "bridge_pc.toml"), encoding="utf-8") as f:
    text = f.read()
text = re.sub(r'(?m)^port = "/dev/ttyUSB0".*$', 'port = "%s"' % pty, text)
text = re.sub(r'(?m)^baud = 38400.*$', "baud = 115200", text)
# This machine is loaded: the reply timeout derived from the baud is for a real line (as --timeout-ms 1000 below).
text = re.sub(r'(?m)^reply_timeout_ms = 0 .*$', "reply_timeout_ms = 200", text)  # below silence_timeout_ms (250)
text = re.sub(r'(?m)^firmware_path = "".*$', 'firmware_path = "%s"' % image, text)
with open(site, "w", encoding="utf-8") as f:
    f.write(text)
# For `vf2d --check` and the daemon: the same site configuration with the Falcon and the safety bus on the
# descriptors the mocks in other processes give vf2d (vf2hil mock-safety-node --fd 4, mock-falcon --fd 5).
site_fd = os.path.join(WORK, "site-fd.toml")
fd_text = re.sub(r'(?m)^interface = "can0".*$', 'interface = "fd:4"', text)
fd_text = re.sub(r'(?m)^\[falcon\]$', '[falcon]\ndevice = "fd:5"', fd_text, count=1)
check(fd_text.count('"fd:4"') == 1 and fd_text.count('device = "fd:5"') == 1, "the site copy names fd:4 and fd:5")
with open(site_fd, "w", encoding="utf-8") as f:
    f.write(fd_text)
# For the first motion: the --check copy at the first run's 10 % override with the viewer port on (the operator's
# requests), and the deadlines of a dedicated real-time PC widened for this shared one (the guide's table).
VIEW_PORT = None
first_text = fd_text
for pattern, repl in [(r'(?m)^speed_override_percent = .*$', "speed_override_percent = 10"),
                      (r'(?m)^lost_timeout_ms = 2 .*$', "lost_timeout_ms = 100"),
                      (r'(?m)^node_heartbeat_timeout_ms = 30 .*$', "node_heartbeat_timeout_ms = 250"),
                      (r'(?m)^tpdo_stale_timeout_ms = 30 .*$', "tpdo_stale_timeout_ms = 250"),
                      (r'(?m)^overrun_budget_per_s = 5 .*$', "overrun_budget_per_s = 1000")]:
    first_text, n = re.subn(pattern, repl, first_text, count=1)
    check(n == 1, "the first-motion copy: %s" % repl)
import socket
with socket.socket() as sk:
    sk.bind(("127.0.0.1", 0))
    VIEW_PORT = sk.getsockname()[1]
first_text += "\n[viewer]\nport = %d\n" % VIEW_PORT
site_first = os.path.join(WORK, "site-first-motion.toml")
with open(site_first, "w", encoding="utf-8") as f:
    f.write(first_text)
scene = os.path.join(WORK, "bridge.vf2map")
subprocess.run([VF2MAP, "gen", "--points", "20000", "--force", "-o", scene], check=True, capture_output=True)
with open(UNIT, encoding="utf-8") as f:
    unit_exec = shlex.split(re.search(r"(?m)^ExecStart=(.*)$", f.read()).group(1))
daemon = None  # the unit's daemon under the mocks, from `systemctl enable --now vf2d` to the `stop` step
daemon_t0 = 0.0


def opt_value(argv, name, default=None):
    return argv[argv.index(name) + 1] if name in argv else default


def start_daemon():
    """The unit's ExecStart under the mocks in other processes: the operator's hands scripted on them."""
    global daemon, daemon_t0
    argv = list(unit_exec)
    argv[0] = VF2D
    i = argv.index("--store")
    argv[i:i + 2] = ["--config", site_first, "--dev-unsigned-config"]
    j = argv.index("--pubkey")
    del argv[j:j + 2]
    argv += ["--map", scene, "--telemetry-dir", os.path.join(WORK, "telemetry"), "--no-status"]
    hands = ["--home-at", "0.5", "--press", "1@1.0-600", "--move", "20,0,0@3-4.5", "--move=-20,0,0@5-7", "--move", "0,0,0@7.5-8.5"]
    daemon_t0 = time.monotonic()
    daemon = subprocess.Popen([VF2HIL, "mock-safety-node", "--fd", "4", "--enable-at", "0.5", VF2HIL, "mock-falcon", "--fd", "5",
                               "--running"] + hands + argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    for pid in [daemon.pid] + [int(p) for p in subprocess.run(["pgrep", "-P", str(daemon.pid)], capture_output=True, text=True).stdout.split()]:
        try:  # the mocks stand for hardware: real-time where allowed (tests/boards_bridge_pc/check_first_motion.py)
            os.sched_setscheduler(pid, os.SCHED_FIFO, os.sched_param(70))
        except OSError:
            pass
    for _ in range(100):  # the technician watches the log (`journalctl -u vf2d -f`) until the node is up
        r = subprocess.run([VF2CTL, "session", "--url", "http://127.0.0.1:%d/" % VIEW_PORT, "state"], capture_output=True, text=True)
        if r.returncode == 0 and "node heartbeat yes" in r.stdout:
            break
        time.sleep(0.1)
    check(r.returncode == 0, "the unit's daemon under the mocks answers on its viewer port: %s" % (r.stdout + r.stderr).strip())


def stop_daemon():
    """SIGTERM to vf2d (the mocks' grandchild), as systemd's stop; the mocks end with it."""
    global daemon
    if daemon is None:
        return
    for falcon_pid in subprocess.run(["pgrep", "-P", str(daemon.pid)], capture_output=True, text=True).stdout.split():
        for vf2d_pid in subprocess.run(["pgrep", "-P", falcon_pid], capture_output=True, text=True).stdout.split():
            os.kill(int(vf2d_pid), signal.SIGTERM)
    try:
        out, _ = daemon.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        daemon.kill()
        out, _ = daemon.communicate()
    check(daemon.returncode == 0, "the unit's daemon stopped in order on SIGTERM (exit %s)" % daemon.returncode)
    check("operator request: teleop" in out and "state Ready -> Teleop" in out,
          "the unit's daemon logged the operator's teleop request and the state Ready -> Teleop")
    if daemon.returncode != 0:
        print(out[-3000:])
    daemon = None


atexit.register(stop_daemon)

# The mock Falcon a technician's hands would make for each step (tools/README.md, --device mock:…).
FALCON_MOCK = {
    "list": "mock",
    "firmware": "mock",  # powered up: the firmware is not running yet
    "home": "mock:running,home-at=1.0",
    "live": "mock:running,home-at=0.5,circle=15,press=1@2-3",
    "led": "mock:running",
    "buttons": "mock:running,press=1@0.5-0.8,press=2@1.0-1.3,press=4@1.5-1.8,press=8@2.0-2.3",
    "force": "mock:running,home-at=0.5,x=20,z=-25",
}
HELD = b"k" * 4_000_000  # a key held for as long as the command reads


def subst(cmd):
    return cmd.replace("/etc/vf2/site.toml", site)


def run(argv, stdin=None, timeout=300, cwd=None):
    r = subprocess.run(argv, input=stdin, capture_output=True, timeout=timeout, cwd=cwd)
    return r.returncode, r.stdout.decode(errors="replace") + r.stderr.decode(errors="replace")


def expect_lines(cmd, out, expected):
    lines = [l.strip() for l in out.splitlines()]
    for e in expected:
        pattern = ".*".join(re.escape(part) for part in e.strip().split("…"))
        check(any(re.fullmatch(pattern, l) for l in lines), "%s: prints '%s'" % (cmd, e.strip()))


not_run = []
for cmd, expected in steps:
    argv = shlex.split(subst(cmd))
    if argv[:3] == ["sudo", "apt", "install"]:
        check(argv[3] == "./vf2_%s_amd64.deb" % VERSION, "%s: the package name is this build's (vf2_%s_amd64.deb)" % (cmd, VERSION))
        not_run.append(cmd)
        continue
    if argv[:4] == ["sudo", "systemctl", "enable", "--now"] and argv[4:] == ["vf2d"]:
        start_daemon()  # the unit's own command line, under the mocks (the guide's table)
        continue
    if argv[0] in ("sudo", "journalctl"):
        not_run.append(cmd)
        continue
    stdin, want_rc, cwd = None, 0, None
    tool = {"vf2ctl": VF2CTL, "vf2d": VF2D}.get(argv[0])
    if tool is None:
        check(False, "%s: no rule to run this command against the mocks" % cmd)
        continue
    argv[0] = tool
    if argv[1:2] == ["falcon"]:
        sub = next((a for a in argv[2:] if a in FALCON_MOCK), None)
        if sub is None or "--device" not in argv:
            check(False, "%s: a Falcon command without --device or of an unknown kind" % cmd)
            continue
        argv[argv.index("--device") + 1] = FALCON_MOCK[sub]
    elif argv[1:2] in (["robot"], ["link-test"]):
        if "--port" not in argv or argv[argv.index("--port") + 1] != "/dev/ttyUSB0":
            check(False, "%s: a robot command not on /dev/ttyUSB0" % cmd)
            continue
        i = argv.index("--port") + 1
        argv[i] = pty
        argv[i + 1:i + 1] = ["--timeout-ms", "1000"]  # this machine is loaded; the derived timeout is for a real line
        if "--falcon-device" in argv:
            argv[argv.index("--falcon-device") + 1] = "mock:running,press=1@0.3-120"
        if "jog" in argv or "check-model" in argv:
            stdin = HELD
    elif argv[1:2] == ["estop"]:
        i = argv.index("--interface") + 1
        if argv[i] != "can0":
            check(False, "%s: an e-stop command not on can0" % cmd)
            continue
        argv[i] = "fd:3"
        mock = [VF2HIL, "mock-safety-node", "--with-controller"] + (["--press-at", "1"] if "press-test" in argv else [])
        argv = mock + argv
    elif argv[1:2] == ["session"]:
        # The operator's requests to the unit's daemon (started at `systemctl enable --now vf2d`).
        if daemon is None or opt_value(argv, "--url") != "http://127.0.0.1:8080/":
            check(False, "%s: a session command without the daemon started before it, or not on http://127.0.0.1:8080/" % cmd)
            continue
        argv[argv.index("--url") + 1] = "http://127.0.0.1:%d/" % VIEW_PORT
        if argv[-1] == "stop":  # the operator moved the grip gently first (the mock's scripted motion, 3–8.5 s)
            time.sleep(max(0.0, daemon_t0 + 8.0 - time.monotonic()))
    elif argv[0] == VF2D and "--check" in argv:
        # The guide's check trusts what the unit's daemon trusts: the same store, the same public key.
        check(opt_value(argv, "--store") == opt_value(unit_exec, "--store") and
              opt_value(argv, "--pubkey", "/etc/vf2/trusted.pub") == opt_value(unit_exec, "--pubkey", "/etc/vf2/trusted.pub"),
              "%s: the same --store and --pubkey as the unit's ExecStart (%s)" % (cmd, " ".join(unit_exec)))
        # Every device a mock in another process: the robot link a pty (vf2hil mock-robot, above), the safety node
        # a socketpair as fd 4, the Falcon a socketpair as fd 5 carrying its FTDI stream.
        i = argv.index("--store")
        argv[i:i + 2] = ["--config", site_fd]
        j = argv.index("--pubkey")
        del argv[j:j + 2]
        check_argv = list(argv)
        argv = [VF2HIL, "mock-safety-node", "--fd", "4", VF2HIL, "mock-falcon", "--fd", "5", "--running"] + argv
    elif argv[0] == VF2D and "--board" in argv and argv[argv.index("--board") + 1] == "sim":
        cwd = WORK
    rc, out = run(argv, stdin=stdin, cwd=cwd)
    ok = rc == want_rc
    if not ok:
        print("---- %s (exit %d)\n%s\n----" % (" ".join(argv), rc, out[-1500:]))
    check(ok, "%s: exit %d%s" % (cmd, rc, "" if want_rc == 0 else " (expected %d here: see below)" % want_rc))
    expect_lines(cmd, out, expected)
    if "--check" in argv:
        check(re.search(r"(?m)^Falcon \(fd:5, an inherited socketpair\): ready$", out) is not None, "%s: the Falcon (mock, fd 5) ready" % cmd)
        check(re.search(r"(?m)^safety node 16 on fd:4 \(an inherited socketpair\): ready$", out) is not None,
              "%s: the safety node (mock, fd 4) ready" % cmd)
        # Negative controls: the same check with nothing on the descriptors, and with the site's own transports
        # (no USB Falcon, no SocketCAN here) — each device line FAILED, naming the device and why; exit 1.
        rc2, out2 = run(check_argv)
        check(rc2 == 1 and "vf2d --check: NOT all devices ready" in out2, "--check without the mocks: exit %d (want 1)" % rc2)
        check(re.search(r"(?m)^Falcon \(fd:5, an inherited socketpair\): FAILED: descriptor 5 is not open", out2) is not None,
              "--check without the mocks: the Falcon line says fd 5 is not open")
        check(re.search(r"(?m)^safety node 16 on fd:4 \(an inherited socketpair\): FAILED: descriptor 4 is not open", out2) is not None,
              "--check without the mocks: the safety-node line says fd 4 is not open")
        rc3, out3 = run(check_argv[:check_argv.index("--config") + 1] + [site] + check_argv[check_argv.index("--config") + 2:])
        check(rc3 == 1 and re.search(r"(?m)^Falcon \(USB, first found\): FAILED: ", out3) is not None,
              "--check on the site's transports: the Falcon line names the USB device (none here)")
        check(re.search(r"(?m)^safety node 16 on CAN interface can0: FAILED: ", out3) is not None,
              "--check on the site's transports: the safety-node line names can0 (no SocketCAN here)")

    if cwd == WORK and "--scenario" in argv:
        # The rehearsal's summary.json names the build, as the site's does: the same commit as `vf2d --version`.
        import glob
        import json
        runs = sorted(glob.glob(os.path.join(WORK, "runs", "*", "summary.json")), key=os.path.getmtime)
        summary = json.load(open(runs[-1])) if runs else {}
        _, version = run([VF2D, "--version"])
        check(summary.get("board") == "sim" and summary.get("vf2_version") == VERSION and summary.get("commit")
              and "(commit %s, %s)" % (summary["commit"], summary.get("build_type")) in version,
              "the sim run's summary.json names the build (%s %s %s; vf2d --version: %s)"
              % (summary.get("vf2_version"), summary.get("commit"), summary.get("build_type"), version.strip()))

stop_daemon()
robot.send_signal(signal.SIGTERM)
rout, _ = robot.communicate(timeout=10)
# The last speed override on the robot's wire is the first motion's (the motion itself is measured by
# tests/boards_bridge_pc/check_first_motion.py: this robot was also jogged and checked by the earlier steps).
try:
    report = json.loads(rout)
    check(report.get("override_percent") == 10.0, "the first motion's 10 %% override reached the mock robot (%s %%)"
          % report.get("override_percent"))
except json.JSONDecodeError:
    check(False, "the mock robot's report is JSON")
for cmd in not_run:
    print("not run here: %s (see the guide's last section)" % cmd)
print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
