#!/usr/bin/env python3
"""Issue #22's table, row by row, through the real command lines: each output as its right-hand column says,
asserted exactly (numbers that come from the robot model are computed here from the tools' own output, so a
model change keeps the test true). Also the unit-mistake warnings of #15 point 10 in vf2ctl validate and
vf2map import.

Usage: check_messages.py VF2CTL VF2MAP CONFIG_DIR WORKDIR
"""
import math
import os
import re
import shutil
import struct
import subprocess
import sys

vf2ctl, vf2map, config_dir, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
os.chdir(work)


def run(*args, expect=None):
    p = subprocess.run(list(args), capture_output=True)
    out, err = p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")
    if expect is not None:
        assert p.returncode == expect, (args, p.returncode, out, err)
    return p.returncode, out, err


def write(name, text, mode="w"):
    with open(name, mode) as f:
        f.write(text)
    return name


def lines_with(text, needle):
    return [l for l in text.splitlines() if needle in l]


# --- vf2ctl validate nope.toml: the file named once, with the reason.
rc, out, err = run(vf2ctl, "validate", "nope.toml", expect=1)
assert out.splitlines()[0] == "error: nope.toml: cannot open: No such file or directory", out
assert out.splitlines()[0].count("nope.toml") == 1
os.makedirs("adir.toml")
rc, out, err = run(vf2ctl, "validate", "adir.toml", expect=1)
assert out.splitlines()[0].startswith("error: adir.toml: cannot "), out

# --- a misspelt key names the nearest valid one.
write("typo.toml", "[vf2]\nk_fn = 30\n")
rc, out, err = run(vf2ctl, "validate", "typo.toml", expect=1)
assert out.splitlines()[0] == ("error: typo.toml:2: key 'vf2.k_fn' = 30: unknown key (misspelt, or not valid in this "
                               "section); did you mean 'k_f_n'?"), out

# --- a value echoed as written.
write("stream.toml", "[haptic]\nstream_length_mm = 0.3\n")
rc, out, err = run(vf2ctl, "validate", "stream.toml", expect=1)
assert out.splitlines()[0] == "error: stream.toml:2: key 'haptic.stream_length_mm' = 0.3: out of range; allowed: [100, 500] mm", out

# --- the default link period: says what is wrong and what to write, one resolution for every figure.
rc, out, err = run(vf2ctl, "validate", os.path.join(config_dir, "vm6083.toml"), expect=0)
w = lines_with(out, "robot_link.period_ms")
assert len(w) == 1, out
m = re.fullmatch(r"warning: .*: key 'robot_link\.period_ms' = 20 \(default\): not set, and the default is too short: "
                 r"closed loop at 38400 baud cannot make a 20 ms period: one exchange \(\$J \+ \$Q out, \$S back = 149 bytes\) "
                 r"takes 38\.81 ms on the wire \+ ([0-9.]+) ms controller response = ([0-9.]+) ms \(thesis §4\.5\.2, §4\.5\.3\.2\), "
                 r"so every cycle stretches to ([0-9.]+) ms\. Write period_ms = ([0-9.]+) in \[robot_link\] to say what the "
                 r"link really does, or baud = 115200 \(a closed-loop exchange then takes [0-9.]+ ms\)", w[0])
assert m, w[0]
assert m.group(2) == m.group(3) == m.group(4), w[0]  # never two numbers for one thing
assert abs(38.81 + float(m.group(1)) - float(m.group(2))) <= 0.011, w[0]

# --- kin fk outside the limits: the value and the limits (read from `vf2ctl show`, the model's own numbers).
rc, show, err = run(vf2ctl, "show", os.path.join(config_dir, "vm6083.toml"), expect=0)
lim = {}
for l in show.splitlines():
    mm = re.match(r"robot\.joints\[6\]\.(min_mm|max_mm)\s+= (\S+)", l)
    if mm:
        lim[mm.group(1)] = mm.group(2)
assert set(lim) == {"min_mm", "max_mm"}, show
q7 = float(lim["max_mm"]) + 50.0
q7_text = ("%g" % q7)
rc, out, err = run(vf2ctl, "kin", "fk", "--config", os.path.join(config_dir, "vm6083.toml"), "0", "0", "0", "0", "0", "0",
                   q7_text, expect=0)
assert lines_with(err, "vf2ctl kin fk: warning:") == [
    f"vf2ctl kin fk: warning: q7 = {q7_text} mm is outside the joint limits [{lim['min_mm']}, {lim['max_mm']}] mm of J7"], err

# --- clearance: the real minimum and which capsule, the threshold separately.
rc, out, err = run(vf2map, "gen", "--points", "20000", "--seed", "1", "--out", "scene.vf2map", expect=0)
rc, out, err = run(vf2ctl, "clearance", "--map", "scene.vf2map", "0", "0", "0", "0", "0", "0", "300", expect=0)
rows = []
for l in out.splitlines()[1:-1]:
    f = l.split()
    if "(not repelled by the map)" in l:
        continue
    rows.append((float(f[4]), f[0], int(f[1])))
assert rows, out
best = min(rows)
assert out.splitlines()[-1] == (f"OK: minimum clearance {best[0]:.1f} mm ({best[1]}, link {best[2]}); threshold --min-mm 0 mm: "
                                f"every environment capsule is at least that clear (20000 map points)"), out
assert best[0] > 0.0, out  # the measured minimum is printed, not the threshold
threshold = best[0] + 1.0
rc, out, err = run(vf2ctl, "clearance", "--map", "scene.vf2map", "--min-mm", "%g" % threshold, "0", "0", "0", "0", "0",
                   "0", "300", expect=1)
assert out.splitlines()[-1] == (f"FAILED: minimum clearance {best[0]:.1f} mm ({best[1]}, link {best[2]}); threshold --min-mm "
                                f"{'%g' % threshold} mm: an environment capsule is closer (20000 map points)"), out

# --- schema: a Markdown table that renders: every row has exactly the header's six cells.
rc, out, err = run(vf2ctl, "schema", expect=0)
rows = out.strip().splitlines()
assert rows[0] == "| key | type | unit | default | allowed | meaning |", rows[0]
for r in rows:
    cells = re.split(r"(?<!\\)\|", r)
    assert cells[0] == "" and cells[-1] == "" and len(cells) == 8, r
assert any("none \\| theta \\| alpha \\| b" in r for r in rows), "the choices are escaped"

# --- vf2map info: figures with the digits that carry information, aligned.
rc, out, err = run(vf2map, "info", "scene.vf2map", expect=0)
body = out.splitlines()[1:]
labels = [l[:22] for l in body]
assert all(l.startswith("  ") and l[22] != " " and l[21] == " " for l in body), out  # one value column
assert [l.strip() for l in labels] == ["points", "classes", "bounds [m]", "extent [m]", "density", "stats voxel [m]",
                                      "occupied voxels", "downsampled at [m]", "index voxel [m]", "hash"], labels
assert re.fullmatch(r"\d+ unknown, \d+ blast, \d+ structure, \d+ restricted", body[1][22:]), body[1]
assert body[5][22:] == "0.1" and body[8][22:] == "0.1", out
assert re.fullmatch(r"\d+, \d+(\.\d+)? points each on average, at most \d+", body[6][22:]), body[6]
for number in re.findall(r"(?<![\w.:])-?\d+\.\d+", out):
    assert len(number.lstrip("-").replace(".", "").lstrip("0")) <= 7, (number, out)

# --- vf2map import: PCD truncated inside its header, binary garbage, truncated binary data.
header = ("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
          "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n")
cut = header[: header.index("COUNT") + 1]
write("cut.pcd", cut)
rc, out, err = run(vf2map, "import", "cut.pcd", "-o", "cut.vf2map", expect=1)
assert err == (f"vf2map import: cut.pcd: line 5: the header ends early at byte {len(cut)}, inside the line 'C' "
               "(truncated?)\n"), err
write("garbage.pcd", bytes((i * 37 + 11) & 0xFF for i in range(256)), "wb")
rc, out, err = run(vf2map, "import", "garbage.pcd", "-o", "g.vf2map", expect=1)
assert err.startswith("vf2map import: garbage.pcd: line 1: binary bytes in the text header at byte 0: '\\x0b0Uz\\x9f"), err
assert all(c == "\n" or (" " <= c < "\x7f") or c == "…" for c in err), repr(err)
data = struct.pack("<6f", 0, 0, 0, 1, 1, 1)
write("short.pcd", header.encode() + data[:20], "wb")
h = len(header)
rc, out, err = run(vf2map, "import", "short.pcd", "-o", "s.vf2map", expect=1)
assert err == (f"vf2map import: short.pcd: byte {h + 20}: truncated point data (2 points × 12 bytes): expected 24 bytes from "
               f"byte {h} to byte {h + 24}, the file ends at byte {h + 20} (4 bytes missing)\n"), err

# --- #15 point 10: a millimetre scan imported without --scale; the same map through vf2ctl validate.
pts = [(0, -600, 0), (500, 700, 400), (250, 0, 200)]
write("mm.xyz", "".join(f"{x} {y} {z}\n" for x, y, z in pts))
rc, out, err = run(vf2map, "import", "mm.xyz", "-o", "mm.vf2map", expect=0)
far = math.sqrt(500 ** 2 + 700 ** 2 + 400 ** 2)
m = re.fullmatch(r"vf2map import: warning: the map mm\.vf2map reaches (\d+) m from the robot base, (\d+) times the arm's "
                 r"reach \(([0-9.]+) m\): imported in mm without --scale 0\.001\? \(re-import it: vf2map import SCAN "
                 r"--scale 0\.001 \.\.\.\)\n", err)
assert m, err
assert int(m.group(1)) == round(far), err
assert abs(int(m.group(2)) - far / float(m.group(3))) <= 0.5 + far * 0.005 / float(m.group(3)), err
rc, out, err = run(vf2map, "import", "mm.xyz", "-o", "m.vf2map", "--scale", "0.001", expect=0)
assert "warning" not in err, err  # negative control
rc, out, err = run(vf2ctl, "validate", os.path.join(config_dir, "vm6083.toml"), "--map", "mm.vf2map")
assert len(lines_with(out, "imported in mm without --scale 0.001?")) == 1, out
rc, out, err = run(vf2ctl, "validate", os.path.join(config_dir, "vm6083.toml"), "--map", "m.vf2map")
assert not lines_with(out, "imported in mm without --scale 0.001?"), out

# Metres in a mm key, radians in a degree key, through validate: warnings (exit 0), naming the fix.
with open(os.path.join(config_dir, "sim.toml")) as f:
    sim = f.read()
at = sim.index("radius_mm = ", sim.index("[[capsules.link]]"))
end = sim.index("\n", at)
line = sim.count("\n", 0, at) + 1
write("radius.toml", sim[:at] + "radius_mm = 0.12" + sim[end:])
rc, out, err = run(vf2ctl, "validate", "radius.toml", expect=0)
assert lines_with(out, "capsules.link[0].radius_mm") == [
    f"warning: radius.toml:{line}: key 'capsules.link[0].radius_mm' = 0.12: implausible for a capsule radius around a "
    "link in mm (plausible: 5 to 1000 mm), plausible in metres; if metres were meant, write radius_mm = 120"], out

# --- rollback twice: the second has nothing older to go to (exit 1), and says so.
run(vf2ctl, "keygen", "--out", "k", expect=0)
for n in (1, 2):
    write(f"c{n}.toml", f"[robot_link]\nspeed_override_percent = {10 * n}.0\n")
    run(vf2ctl, "sign", f"c{n}.toml", "--key", "k.key", "-o", f"c{n}.vf2b", expect=0)
    run(vf2ctl, "flash", f"c{n}.vf2b", "--store", "store", "--pub", "k.pub", expect=0)
rc, out, err = run(vf2ctl, "rollback", "--store", "store", "--pub", "k.pub", expect=0)
assert out.startswith("vf2ctl rollback: slot A is active again (generation 3)"), out
rc, out, err = run(vf2ctl, "rollback", "--store", "store", "--pub", "k.pub", expect=1)
assert err == ("error: nothing older to roll back to: slot A is active since a rollback (generation 3), and slot B holds "
               "the newer configuration it replaced; to use that one again, flash its bundle\n"
               "vf2ctl rollback: rollback refused: nothing older to roll back to; slot A stays active\n"), err
print("every row of #22 reads as its right-hand column")
