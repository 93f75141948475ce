#!/usr/bin/env python3
"""The --json documents of vf2ctl (validate, show, diff) and vf2map (gen, import, info) parse, carry
the documented keys, and carry strings that need escaping intact: every file lives in a directory whose
name has a double quote, a backslash, a tab and UTF-8 (JSON escapes the first three, passes UTF-8).

Usage: check_json_outputs.py VF2CTL VF2MAP CONFIG_DIR FIXTURES_DIR WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

vf2ctl, vf2map, config_dir, fixtures, work = sys.argv[1:6]
nasty = os.path.join(work, 'dir "quoted" back\\slash\ttab µm ≤')
shutil.rmtree(work, ignore_errors=True)
os.makedirs(nasty)


def run(*args, expect=0):
    p = subprocess.run(list(args), capture_output=True, text=True)
    assert p.returncode == expect, (args, p.returncode, p.stdout, p.stderr)
    return json.loads(p.stdout)


# validate: a refused file, its diagnostics with the path as given, line numbers as integers.
bad = os.path.join(nasty, "out_of_range.toml")
shutil.copy(os.path.join(fixtures, "out_of_range.toml"), bad)
d = run(vf2ctl, "validate", "--json", bad, expect=1)
assert d["ok"] is False and list(d) == ["ok", "errors", "warnings"], d
assert d["errors"], d
first = d["errors"][0]
assert list(first) == ["file", "line", "key", "value", "message"], first
assert first["file"] == bad and first["key"] == "robot.frames[0].joint" and first["value"] == "9", first
assert isinstance(first["line"], int) and first["line"] == 5, first
d = run(vf2ctl, "validate", "--json", os.path.join(config_dir, "vm6083.toml"))
assert d == {"ok": True, "errors": [], "warnings": d["warnings"]}, d

# show: every key once, in the schema's order, value as text and whether it is the default.
a_path, b_path = os.path.join(config_dir, "vm6083.toml"), os.path.join(config_dir, "sim.toml")
show_a = run(vf2ctl, "show", "--json", a_path)
show_b = run(vf2ctl, "show", "--json", b_path)
assert show_a["robot.frames[0].alpha_deg"] == {"value": "0", "default": True}, show_a["robot.frames[0].alpha_deg"]
for v in show_a.values():
    assert list(v) == ["value", "default"] and isinstance(v["value"], str) and isinstance(v["default"], bool), v

# diff: exactly the keys whose effective values differ, checked against the two show documents.
d = run(vf2ctl, "diff", "--json", a_path, b_path)
assert d["identical"] is False and d["changes"], d
want = {k for k in set(show_a) | set(show_b)
        if show_a.get(k, {}).get("value", "") != show_b.get(k, {}).get("value", "")}
assert {c["key"] for c in d["changes"]} == want, (want, d["changes"])
for c in d["changes"]:
    assert c["from"] == show_a.get(c["key"], {}).get("value", "") and c["to"] == show_b.get(c["key"], {}).get("value", ""), c

# vf2map gen / info: the path round-trips, the hash agrees, float32 parameters print as their decimals.
scene = os.path.join(nasty, "scene.vf2map")
g = run(vf2map, "gen", "--points", "500", "--seed", "3", "--out", scene, "--json")
assert list(g) == ["out", "points", "classes", "seed", "hash"] and g["out"] == scene and g["points"] == 500 and g["seed"] == 3, g
assert sum(g["classes"].values()) == 500 and g["classes"]["restricted"] == 0, g  # no panel asked for
info_text = subprocess.run([vf2map, "info", scene, "--json"], capture_output=True, text=True, check=True).stdout
info = json.loads(info_text)
assert info["file"] == scene and info["points"] == 500 and info["hash"] == g["hash"], info
assert '"index_voxel_m": 0.1,' in info_text, info_text  # the float 0.1f written as 0.1
assert all(lo <= hi for lo, hi in zip(info["bounds_min"], info["bounds_max"])), info

# vf2map import: two points, their float32 coordinates back as the decimals that were written.
xyz = os.path.join(nasty, "two.xyz")
with open(xyz, "w", encoding="utf-8") as f:
    f.write("0.1 0.2 0.3\n1 2 3\n")
out = os.path.join(nasty, "two.vf2map")
i = run(vf2map, "import", xyz, "-o", out, "--json")
assert i["input"] == xyz and i["output"] == out and i["read"] == 2 and i["points"] == 2, i
assert i["bounds_min"] == [0.1, 0.2, 0.3] and i["bounds_max"] == [1.0, 2.0, 3.0], i
assert i["hash"] == run(vf2map, "info", out, "--json")["hash"], i
print("ok")
