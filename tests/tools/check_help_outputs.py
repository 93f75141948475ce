#!/usr/bin/env python3
"""Walks every sub-command's --help of the given tools (recursively, from each --help's "Subcommands:" list) and
runs the error paths the tools' READMEs list (and #22's), and checks every output, stdout and stderr: no
non-printable bytes (only printable UTF-8, newline and tab), and no number with more digits than carry
information (more than 7 significant digits: a float32 has 7, a rounded figure fewer), e.g. 0.100000001,
3211.45097 or 0.29999999999999999. A --json document on stdout is data and keeps its precision.

Usage: check_help_outputs.py WORKDIR CONFIG_DIR VF2MAP TOOL...
"""
import json
import os
import re
import shutil
import subprocess
import sys
import unicodedata

work, config_dir, vf2map, tools = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
os.chdir(work)
NUMBER = re.compile(r"(?<![\w.:/-])-?\d+\.\d+(?:[eE][-+]?\d+)?(?![\w.])")
checked = []


def check(args, data, stream):
    where = f"{' '.join(args)} ({stream})"
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise AssertionError(f"{where}: not UTF-8 at byte {e.start}: {data[max(0, e.start - 20):e.start + 20]!r}")
    for i, c in enumerate(text):
        if c in "\n\t":
            continue
        assert unicodedata.category(c)[0] != "C", f"{where}: non-printable {c!r} at character {i}: {text[max(0, i - 30):i + 30]!r}"
    if stream == "stdout" and text.lstrip().startswith(("{", "[")):
        try:
            json.loads(text)
            return  # a --json document is data: its numbers keep their precision (check_json_outputs.py)
        except ValueError:
            pass
    for n in NUMBER.findall(text):
        mantissa = n.lstrip("-").split("e")[0].split("E")[0].replace(".", "").lstrip("0")
        assert len(mantissa) <= 7, f"{where}: {n} has more digits than carry information:\n{text}"


# Negative controls: the check must fail on what #22 found (a float's noise digits, raw bytes on the terminal).
for bad in (b"= 0.29999999999999999: out of range", b"voxels at 0.100000001 m", b"density 3211.45097",
            b"unknown header keyword '\x89PNG\x1a'", b"\xff\xfe"):
    try:
        check(["self-test"], bad, "stderr")
    except AssertionError:
        continue
    raise SystemExit(f"the output check accepts {bad!r}")
check(["self-test"], "µm ≤ 0.5675 mm, 1e-07, 41.51 ms, blake2b-256:00ff\n".encode(), "stderr")


def run(args, want=None):
    p = subprocess.run(args, capture_output=True, timeout=120)
    check(args, p.stdout, "stdout")
    check(args, p.stderr, "stderr")
    if want is not None:
        assert (p.returncode == 0) == (want == 0), (args, p.returncode, p.stdout, p.stderr)
    checked.append(" ".join(os.path.basename(a) if i == 0 else a for i, a in enumerate(args)))
    return p.stdout.decode()


def subcommands(help_text):
    subs, inside = [], False
    for line in help_text.splitlines():
        if re.match(r"^subcommands:\s*$", line, re.I):
            inside = True
            continue
        if inside:
            if not line.strip():
                break
            m = re.match(r"^\s+(\S+)", line)
            if m:
                subs.append(m.group(1))
    return subs


def walk(prefix):
    text = run(prefix + ["--help"], want=0)
    for s in subcommands(text):
        walk(prefix + [s])


for tool in tools:
    walk([tool])

vf2ctl = next((t for t in tools if os.path.basename(t) == "vf2ctl"), None)
if vf2ctl:
    # The error paths of core/config/README.md, boards/common/README.md and #22 (each must fail, cleanly).
    with open("typo.toml", "w") as f:
        f.write("[vf2]\nk_fn = 30\n[haptic]\nstream_length_mm = 0.3\n")
    open("empty.vf2b", "w").close()
    errors = [
        ["validate", "nope.toml"], ["validate", "typo.toml"],
        ["validate", os.path.join(config_dir, "examples", "violates_4_36.toml")],
        ["show", "typo.toml"], ["diff", "typo.toml", "nope.toml"],
        ["sign", "typo.toml", "--unsigned", "-o", "x.vf2b"], ["sign", os.path.join(config_dir, "sim.toml"), "-o", "x.vf2b"],
        ["verify", "empty.vf2b"], ["verify", "nope.vf2b"], ["flash", "empty.vf2b", "--store", "store"],
        ["status", "--store", "store"], ["rollback", "--store", "store"],
        ["kin", "fk", "0", "0", "0"], ["kin", "fk", "--config", "nope.toml", "0", "0", "0", "0", "0", "0", "100"],
        ["clearance", "0", "0", "0", "0", "0", "0", "300"], ["clearance", "--map", "nope.vf2map", "0", "0", "0", "0", "0", "0", "300"],
        ["frobnicate"],
    ]
    for e in errors:
        run([vf2ctl] + e, want=1)
    run([vf2ctl, "kin", "fk", "0", "0", "0", "0", "0", "0", "5000"], want=0)  # a warning, exit 0
with open("garbage.pcd", "wb") as f:
    f.write(bytes((i * 37 + 11) & 0xFF for i in range(256)))
with open("short.pcd", "w") as f:
    f.write("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nC")
with open("mm.xyz", "w") as f:
    f.write("0 -600 0\n500 700 400\n")
for e in [["import", "garbage.pcd", "-o", "g.vf2map"], ["import", "short.pcd", "-o", "s.vf2map"],
          ["import", "nope.pcd", "-o", "n.vf2map"], ["import", "scan.las", "-o", "n.vf2map"], ["info", "nope.vf2map"],
          ["info", "garbage.pcd"], ["gen", "--points", "0", "--out", "z.vf2map"]]:
    run([vf2map] + e, want=1)
run([vf2map, "import", "mm.xyz", "-o", "mm.vf2map"], want=0)  # the scale warning
run([vf2map, "gen", "--points", "3000", "--out", "scene.vf2map"], want=0)
run([vf2map, "info", "scene.vf2map"], want=0)
if vf2ctl:
    run([vf2ctl, "clearance", "--map", "scene.vf2map", "0", "0", "0", "0", "0", "0", "300"], want=0)
    run([vf2ctl, "validate", os.path.join(config_dir, "vm6083.toml"), "--map", "mm.vf2map"], want=1)
print(f"{len(checked)} outputs checked: printable, no spurious digits")
