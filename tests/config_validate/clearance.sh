#!/bin/sh
# vf2ctl clearance against a generated bridge scene: exit codes 0 / 1 / 2 and per-link output.
# usage: clearance.sh VF2CTL VF2MAP WORKDIR
set -eu
VF2CTL=$1 VF2MAP=$2 W=$3
rm -rf "$W" && mkdir -p "$W"
fail() { echo "FAIL: $*" >&2; exit 1; }
"$VF2MAP" gen --points 20000 --seed 5 --out "$W/scene.vf2map" >/dev/null

# The thesis pose (q7 = 200 mm): every capsule clear of the scene, one line per capsule of [capsules].
"$VF2CTL" clearance --map "$W/scene.vf2map" 0 0 0 0 0 0 200 >"$W/out.txt" || fail "clearance at the thesis pose exited $?"
cat "$W/out.txt"
for c in turret shoulder upper_arm elbow forearm wrist nozzle nozzle_tip; do
  grep -q "^$c " "$W/out.txt" || fail "no line for capsule $c"
done
# The summary names the measured minimum (the smallest clearance of the table) and its capsule, then the threshold.
python3 - "$W/out.txt" <<'PY' || fail "the OK summary does not name the real minimum"
import sys
lines = open(sys.argv[1]).read().splitlines()
rows = [(float(l.split()[4]), l.split()[0], l.split()[1]) for l in lines[1:-1] if "(not repelled" not in l]
c, name, link = min(rows)
want = (f"OK: minimum clearance {c:.1f} mm ({name}, link {link}); threshold --min-mm 0 mm: every environment capsule "
        "is at least that clear (20000 map points)")
assert lines[-1] == want, (lines[-1], want)
PY

# JSON: eight capsules with clearance and points.
"$VF2CTL" clearance --json --map "$W/scene.vf2map" 0 0 0 0 0 0 200 >"$W/out.json"
python3 - "$W/out.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["ok"] is True and d["map_points"] == 20000, d
assert [l["capsule"] for l in d["links"]] == ["turret", "shoulder", "upper_arm", "elbow", "forearm", "wrist", "nozzle", "nozzle_tip"]
for l in d["links"]:
    assert l["clearance_mm"] is not None and len(l["obstacle_mm"]) == 3 and len(l["link_point_mm"]) == 3, l
    # the link point lies on the capsule surface: |obstacle - link point| == clearance
    dist = sum((a - b) ** 2 for a, b in zip(l["obstacle_mm"], l["link_point_mm"])) ** 0.5
    assert abs(dist - abs(l["clearance_mm"])) < 0.2, (l, dist)
PY

# A demanded clearance no pose can have → failed check (1).
set +e
"$VF2CTL" clearance --min-mm 100000 --map "$W/scene.vf2map" 0 0 0 0 0 0 200 >/dev/null; rc=$?
[ $rc -eq 1 ] || fail "--min-mm 100000 exited $rc, expected 1"
# A pose outside the joint limits (J1 ±170°) → 1, with the reason.
"$VF2CTL" clearance --map "$W/scene.vf2map" 200 0 0 0 0 0 200 2>"$W/err.txt"; rc=$?
[ $rc -eq 1 ] || fail "outside limits exited $rc, expected 1"
grep -q "q1 = 200 deg is outside the joint limits \[-170, 170\] deg" "$W/err.txt" || fail "no limit message"
# Six joints → usage (2); no map → usage (2); a corrupt map → 1.
"$VF2CTL" clearance --map "$W/scene.vf2map" 0 0 0 0 0 0 2>/dev/null; rc=$?
[ $rc -eq 2 ] || fail "six joints exited $rc, expected 2"
"$VF2CTL" clearance 0 0 0 0 0 0 200 2>/dev/null; rc=$?
[ $rc -eq 2 ] || fail "no map exited $rc, expected 2"
head -c 100 "$W/scene.vf2map" >"$W/cut.vf2map"
"$VF2CTL" clearance --map "$W/cut.vf2map" 0 0 0 0 0 0 200 2>/dev/null; rc=$?
[ $rc -eq 1 ] || fail "truncated map exited $rc, expected 1"
# vf2ctl validate against a map: the capacity rule through the CLI, with its line and reason.
printf '[map]\nmax_points = 1000\n' >"$W/small.toml"
"$VF2CTL" validate "$W/small.toml" --map "$W/scene.vf2map" >"$W/val.txt"; rc=$?
[ $rc -eq 1 ] || fail "validate of a too-small capacity exited $rc, expected 1"
grep -q "small.toml:2: key 'map.max_points' = 1000: the map $W/scene.vf2map has 20000 points; allowed: max_points ≥ 20000" "$W/val.txt" \
  || { cat "$W/val.txt"; fail "no capacity message"; }
# map.file named but missing: refused, naming the key.
printf '[map]\nfile = "absent.vf2map"\n' >"$W/absent.toml"
"$VF2CTL" validate "$W/absent.toml" >"$W/val.txt"; rc=$?
[ $rc -eq 1 ] || fail "validate with a missing map exited $rc, expected 1"
grep -q "absent.toml:2: key 'map.file' = \"absent.vf2map\": the map cannot be used" "$W/val.txt" || { cat "$W/val.txt"; fail "no missing-map message"; }
echo "clearance: all checks passed"
