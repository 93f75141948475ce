#!/bin/sh
# vf2map and material classes (issue 20), as a technician runs them: gen with a restricted panel, classify a
# box, import a labelled PCD, and the error for a label nobody mapped. Exact output lines are checked.
set -eu
VF2MAP=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR"
fail() { echo "FAIL: $*"; exit 1; }

"$VF2MAP" gen --points 20000 --seed 2 --restricted-panel --out "$DIR/panel.vf2map" > "$DIR/gen.txt"
grep -q "restricted" "$DIR/gen.txt" || fail "gen does not report restricted points: $(cat "$DIR/gen.txt")"
"$VF2MAP" info --json "$DIR/panel.vf2map" > "$DIR/info.json"
python3 - "$DIR/info.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c = d["classes"]
assert d["version"] == 2, d
assert c["restricted"] > 50 and c["blast"] > 500 and c["structure"] > 5000 and c["unknown"] == 0, c
assert sum(c.values()) == d["points"], (c, d["points"])
PY
# Without the panel: no restricted points.
"$VF2MAP" gen --points 20000 --seed 2 --out "$DIR/plain.vf2map" > /dev/null
"$VF2MAP" info --json "$DIR/plain.vf2map" | python3 -c "import json,sys; assert json.load(sys.stdin)['classes']['restricted'] == 0"

# A technician marks a cable tray on the web (a box) restricted.
"$VF2MAP" classify "$DIR/plain.vf2map" -o "$DIR/tray.vf2map" --class restricted --box 1.1 -0.2 0.6 1.3 0.2 0.7 --json > "$DIR/cls.json"
python3 - "$DIR/cls.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["painted"] > 0 and d["classes"]["restricted"] == d["painted"], d
PY
"$VF2MAP" classify "$DIR/plain.vf2map" -o "$DIR/x.vf2map" --class plywood --box 0 0 0 1 1 1 2> "$DIR/err.txt" && fail "unknown class accepted"
grep -qx 'vf2map classify: --class: unknown class "plywood", expected unknown, blast, structure or restricted' "$DIR/err.txt" ||
  fail "unexpected message: $(cat "$DIR/err.txt")"

# A labelled PCD scan (label 7 = the plywood of this classifier).
cat > "$DIR/scan.pcd" <<'PCD'
VERSION 0.7
FIELDS x y z label
SIZE 4 4 4 4
TYPE F F F U
COUNT 1 1 1 1
WIDTH 3
HEIGHT 1
POINTS 3
DATA ascii
1.0 0.0 0.5 1
1.0 0.5 0.5 7
1.0 -0.5 0.5 2
PCD
"$VF2MAP" import "$DIR/scan.pcd" -o "$DIR/scan.vf2map" --label-field label --label-map 1=blast --label-map 7=restricted \
  --label-map 2=structure > "$DIR/import.txt"
grep -q "3 points (0 unknown, 1 blast, 1 structure, 1 restricted)" "$DIR/import.txt" || fail "import summary: $(cat "$DIR/import.txt")"
"$VF2MAP" import "$DIR/scan.pcd" -o "$DIR/scan2.vf2map" --label-field label 2> "$DIR/err2.txt" && fail "label 7 accepted without a map"
grep -q "scan.pcd: field label: point 1 has label 7, not one of the labels mapped" "$DIR/err2.txt" ||
  fail "unexpected message: $(cat "$DIR/err2.txt")"
echo "ok"
