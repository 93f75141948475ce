#!/usr/bin/env python3
"""vf2ctl falcon against MockFalcon (--device mock:…): the real driver (drivers/falcon FalconDevice and its
firmware loader) talks to the mock through FtdiMemoryLink, the transport the sim board uses, byte for byte.
What the mock device saw on its end of the wire (packets, motor commands, the force its grip felt, the LEDs)
is printed by vf2ctl under "mock". And a Falcon grip button as the dead-man of `vf2ctl robot jog`, against
vf2hil mock-robot on a pty.

usage: check_falcon_commissioning.py VF2CTL VF2HIL WORKDIR
"""
import atexit
import json
import math
import os
import signal
import subprocess
import sys
import time

from mock_robot import MockRobot

VF2CTL, VF2HIL, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(WORK, exist_ok=True)
failures = []
KGF = 9.80665


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def falcon(device, *args, config=None, timeout=60):
    cmd = [VF2CTL, "falcon", "--device", device, "--json"] + (["--config", config] if config else []) + list(args)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    try:
        doc = json.loads(r.stdout)
    except json.JSONDecodeError:
        print("not JSON: %s\nstderr: %s" % (r.stdout[:400], r.stderr[-400:]))
        doc = {}
    return r.returncode, doc, r.stderr


image = os.path.join(WORK, "falcon_firmware.bin")
with open(image, "wb") as f:
    f.write(bytes((i * 131 + 7) & 0xFF for i in range(4096)))
other = os.path.join(WORK, "other_firmware.bin")
with open(other, "wb") as f:
    f.write(bytes((i * 17 + 3) & 0xFF for i in range(4096)))

# 1. list: the firmware state from the loader's probe alone (nothing uploaded).
rc, d, _ = falcon("mock:serial=FAL123", "list")
check(rc == 0 and d["count"] == 1 and d["falcons"][0]["serial"] == "FAL123" and d["falcons"][0]["firmware"] == "not loaded",
      "list: one mock Falcon, serial FAL123, firmware not loaded (%s)" % d.get("falcons"))
rc, d, _ = falcon("mock:running", "list")
check(rc == 0 and d["falcons"][0]["firmware"] == "running", "list: a running firmware is reported running")

# 2. firmware: loaded through the bootloader byte by byte, progress on stderr; the mock confirms the upload.
rc, d, err = falcon("mock", "--firmware", image, "firmware")
check(rc == 0 and d["result"] == "loaded" and d["bytes_uploaded"] == 4096 and d["mock"]["uploads_completed"] == 1
      and d["mock"]["phase"] == "running", "firmware: 4096 bytes loaded, the mock runs it (%s)" % d.get("result"))
check("of 4096 bytes" in err, "firmware: progress on stderr ('... of 4096 bytes')")
check(d.get("zero_force_sent") is True and d["mock"]["last_packet_zero_force"], "firmware: ends with the zero-force packet")
rc, d, _ = falcon("mock:running", "--firmware", image, "firmware")
check(rc == 0 and d["result"] == "already running" and d["bytes_uploaded"] == 0, "firmware: already running -> nothing loaded")
# The mock's bootloader expects another image: the loaded one does not run; the loader names it.
rc, d, _ = falcon("mock:image=" + other, "--firmware", image, "firmware", timeout=120)
check(rc == 1 and d["result"] == "failed" and "attempt" in d["error"], "firmware: a wrong image fails, exit 1 (%s)" % d.get("error", "")[:160])
rc, d, _ = falcon("mock", "firmware")
check(rc == 1 and "firmware_path" in d.get("error", ""), "firmware: no image and none running: exit 1, says [falcon] firmware_path")

# 3. home: homed when the grip is pulled out past the index marks; not homed without it (the negative control).
rc, d, _ = falcon("mock:running,home-at=0.3", "home", "--timeout-s", "10")
check(rc == 0 and d["homed"] and d["mock"]["homed_mask"] == 7, "home: all three motors homed (%s s)" % d.get("seconds"))
rc, d, _ = falcon("mock:running", "home", "--timeout-s", "1")
check(rc == 1 and d["homed"] is False and d["position_mm"] is None and d["zero_force_sent"],
      "home without pulling the grip out: not homed, exit 1, position null, zero force sent")

# 4. live: the grip on a 20 mm circle is seen on it once homed; a button press is seen; encoders change.
rc, d, _ = falcon("mock:running,home-at=0.1,circle=20,press=1@0.7-1.0", "live", "--seconds", "2", "--rate-hz", "20")
homed = [s for s in d.get("samples", []) if s["homed"] and s["t_s"] > 0.7]
radii = [math.hypot(s["position_mm"][0], s["position_mm"][1]) for s in homed]
check(rc == 0 and len(d["samples"]) >= 20 and len(homed) >= 10, "live: %d samples, %d homed after 0.7 s" % (len(d.get("samples", [])), len(homed)))
check(radii and max(abs(r - 20.0) for r in radii) < 0.1,
      "live: the grip on the 20 mm circle (radius %.3f..%.3f mm)" % (min(radii or [0]), max(radii or [0])))
check(d.get("buttons_seen", 0) & 1 and len({tuple(s["encoders"]) for s in d["samples"]}) > 5, "live: button 1 seen, encoders move")

# 5. led: the mock's LEDs went red, green, blue, all, off in that order (what crossed the wire).
rc, d, _ = falcon("mock:running", "led", "--step-s", "0.2")
seen = d.get("mock", {}).get("leds_seen", [])
want = ["red", "green", "blue", "red+green+blue", "off"]
it = iter(seen)
check(rc == 0 and all(w in it for w in want), "led: the mock saw %s" % seen)

# 6. buttons: each button pressed and released; one never pressed is named (the negative control).
presses = "press=1@0.2-0.4,press=2@0.5-0.7,press=4@0.8-1.0,press=8@1.1-1.3"
rc, d, _ = falcon("mock:running," + presses, "buttons", "--seconds", "5")
check(rc == 0 and d["missing"] == [] and all(b["released_s"] is not None for b in d["buttons"]), "buttons: all four seen")
rc, d, _ = falcon("mock:running,press=1@0.2-0.4,press=2@0.5-0.7,press=4@0.8-1.0", "buttons", "--seconds", "2")
check(rc == 1 and d["missing"] == [4], "buttons: button 4 never pressed -> missing [4], exit 1")

# 7. force: spring + wall felt at the mock's grip as the law asks, within the configured limits.
rc, d, _ = falcon("mock:running,home-at=0.1,x=30,z=-30", "force", "--seconds", "1.2", "--spring-n-per-mm", "0.1")
felt = d.get("mock", {}).get("last_felt_force_n", [0, 0, 0])
# At rest at (30, 0, -30) mm: spring (-3, 0, +3) N, wall 10 mm deep at 1 N/mm: +10 N on z.
check(rc == 0 and abs(felt[0] + 3.0) < 0.1 and abs(felt[1]) < 0.1 and abs(felt[2] - 13.0) < 0.2,
      "force: the resting grip feels (%.3f, %.3f, %.3f) N = (-3, 0, 3 + 10 from the wall)" % tuple(felt))
check(d.get("zero_force_sent") and d["mock"]["last_packet_zero_force"], "force: the last packet the mock received is zero force")
rc, d, _ = falcon("mock:running,home-at=0.1,x=30,z=-30", "force", "--seconds", "1.2", "--no-wall")
felt = d.get("mock", {}).get("last_felt_force_n", [0, 0, 0])
check(rc == 0 and abs(felt[2] - 3.0) < 0.1, "force --no-wall: Fz %.3f N (the spring only: 3)" % felt[2])
# A spring too stiff for the device: the law asks 60 N, the grip feels the configured clamp.
rc, d, _ = falcon("mock:running,home-at=0.1,x=30", "force", "--seconds", "1", "--spring-n-per-mm", "2", "--no-wall")
felt = d.get("mock", {}).get("last_felt_force_n", [0, 0, 0])
check(rc == 0 and d["law_max_n"][0] >= 59 and abs(abs(felt[0]) - 0.7 * KGF) < 0.05 and d["saturated_writes"] == 0,
      "force: law asks %.1f N, the resting grip feels %.3f N = the 0.7 kgf limit" % (d.get("law_max_n", [0])[0], felt[0]))
cfg = os.path.join(WORK, "low_force.toml")
with open(cfg, "w") as f:
    f.write("[falcon.force]\nmax_xy_kgf = 0.3\nmax_z_kgf = 0.5\n")
rc, d, _ = falcon("mock:running,home-at=0.1,x=30", "force", "--seconds", "1", "--spring-n-per-mm", "2", "--no-wall", config=cfg)
felt = d.get("mock", {}).get("last_felt_force_n", [0, 0, 0])
check(rc == 0 and abs(abs(felt[0]) - 0.3 * KGF) < 0.05 and d["limits_n"][0] == round(0.3 * KGF, 3),
      "force with [falcon.force] max_xy_kgf = 0.3: the grip feels %.3f N (the configured limit, not a fixed one)" % felt[0])
# Not homed: no force at all.
rc, d, _ = falcon("mock:running,x=30", "force", "--seconds", "1", "--home-timeout-s", "0.5")
check(rc == 1 and max(d["mock"]["max_felt_force_n"]) == 0.0 and d["zero_force_sent"], "force without homing: refused, nothing felt")

# 8. Ctrl-C: zero force on the wire, exit 0; a pulled cable: named, zero force NOT sent (the check can fail).
p = subprocess.Popen([VF2CTL, "falcon", "--device", "mock:running,home-at=0.1,x=30", "--json", "force", "--seconds", "0"],
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
atexit.register(lambda: p.poll() is None and p.kill())
time.sleep(1.5)
p.send_signal(signal.SIGINT)
out, err = p.communicate(timeout=20)
d = json.loads(out) if out.strip().startswith("{") else {}
check(p.returncode == 0 and d.get("interrupted") and d.get("zero_force_sent") and d["mock"]["last_packet_zero_force"]
      and d["mock"]["max_felt_force_n"][0] > 2.9, "force, Ctrl-C: forces were felt, then the zero-force packet, exit 0")
rc, d, _ = falcon("mock:running,home-at=0.1,x=30,unplug-at=1.0", "force", "--seconds", "3")
check(rc == 1 and "USB" in d.get("error", "") and d["zero_force_sent"] is False and not d["mock"]["last_packet_zero_force"],
      "force, cable pulled: exit 1, '%s', zero force NOT sent (said so)" % d.get("error", "")[:80])

# 9. usage and a missing device.
r = subprocess.run([VF2CTL, "falcon", "--device", "serial:/dev/ttyUSB0", "list"], capture_output=True, text=True)
check(r.returncode == 2 and "expected usb, usb:SERIAL or mock" in r.stderr, "falcon --device serial:…: usage error (2), named")
r = subprocess.run([VF2CTL, "falcon", "--device", "mock:warp=9", "live"], capture_output=True, text=True)
check(r.returncode == 2 and "unknown" in r.stderr, "falcon --device mock:warp=9: usage error (2), the option named")
r = subprocess.run([VF2CTL, "falcon", "--device", "usb:NOSUCH", "home"], capture_output=True, text=True, timeout=30)
check(r.returncode == 1 and ("NOSUCH" in r.stderr or "libusb" in r.stderr), "falcon on a Falcon that is not there: exit 1 (%s)" % r.stderr.strip()[:120])


# 10. A Falcon button as the dead-man of vf2ctl robot jog (the robot: vf2hil mock-robot on a pty).
def Robot(name, *args):
    return MockRobot(VF2HIL, WORK, name, *args)


def jog(robot, falcon_device, *args):
    r = subprocess.run([VF2CTL, "robot", "--port", robot.link, "--baud", "115200", "--timeout-ms", "1000", "jog", "--deadman", "falcon",
                        "--falcon-device", falcon_device, *args], capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    return r.returncode, r.stdout.strip(), r.stderr


m = Robot("fjog", "--max-speed-deg-s", "720")
rc, out, err = jog(m, "mock:running,press=1@0.3-60", "--joint", "1", "--step-deg", "2")
stats = m.stop()
check(rc == 0 and out == "J1 jogged 2 deg: 0 -> 2 deg (model); held ($H acknowledged)" and abs(stats["joints_deg"][0] - 2.0) < 0.002,
      "jog, Falcon button 1 held: '%s'" % out)
m = Robot("frelease", "--max-speed-deg-s", "20")  # 2 deg/s at 10 %: 5 deg take 2.5 s
rc, out, err = jog(m, "mock:running,press=1@0.2-1.2", "--joint", "3", "--step-deg", "5")
stats = m.stop()
check(rc == 1 and "dead-man released (Falcon button 1); held ($H acknowledged)" in out and 0.1 < stats["joints_deg"][2] < 4.0,
      "jog, Falcon button released mid-motion: stopped short (J3 = %s deg): %s" % (stats["joints_deg"][2], out))
m = Robot("fother", "--max-speed-deg-s", "720")
rc, out, err = jog(m, "mock:running,press=2@0.2-60", "--joint", "1", "--step-deg", "2")
stats = m.stop()
check(rc == 1 and stats["joint_commands"] == 0, "jog, another button (2) held: not the dead-man, no $J on the line")
m = Robot("flost", "--max-speed-deg-s", "20")
rc, out, err = jog(m, "mock:running,press=1@0.2-60,unplug-at=1.0", "--joint", "3", "--step-deg", "5")
stats = m.stop()
check(rc == 1 and "Falcon dead-man lost" in out and "$H acknowledged" in out and stats["joints_deg"][2] < 4.0,
      "jog, Falcon unplugged mid-motion: stopped with $H: %s" % out[:140])

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
