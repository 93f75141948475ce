#!/bin/sh
# The technician's walkthrough of boards/common/README.md, end to end with the real tools:
# import a scan → keygen → sign → verify → flash → status → flash again → rollback, plus the refusals.
# Usage: walkthrough.sh VF2CTL VF2MAP FIXTURES_DIR
set -eu
VF2CTL=$1
VF2MAP=$2
FIX=$3
WORK=$(mktemp -d /tmp/vf2_walkthrough_XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"

fail() { echo "FAILED: $*" >&2; exit 1; }
# json_true EXPR: the Python expression EXPR holds for the JSON document in out.txt (as d).
json_true() { python3 -c "import json, sys; d = json.load(open('out.txt')); sys.exit(0 if ($1) else 1)"; }
expect_rc() { want=$1; shift; set +e; "$@" >out.txt 2>err.txt; rc=$?; set -e; [ "$rc" -eq "$want" ] || { cat out.txt err.txt >&2; fail "exit $rc, expected $want: $*"; }; }

expect_rc 0 "$VF2MAP" import "$FIX/cloud_binary_compressed.pcd" -o bridge.vf2map --transform 0 0 0.5 0 0 90 --voxel 0.05
expect_rc 0 "$VF2MAP" info bridge.vf2map --json
HASH=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["hash"])' out.txt)
printf '[board]\nname = "bridge_pc"\n[map]\nfile = "bridge.vf2map"\nhash = "%s"\n' "$HASH" > site.toml

expect_rc 0 "$VF2CTL" keygen --out site
[ "$(stat -c %a site.key)" = 600 ] || fail "site.key mode"
[ "$(stat -c %a site.pub)" = 644 ] || fail "site.pub mode"
expect_rc 1 "$VF2CTL" keygen --out site                       # refuses to overwrite
expect_rc 0 "$VF2CTL" sign site.toml --key site.key --map bridge.vf2map -o site.bundle
expect_rc 0 "$VF2CTL" verify site.bundle --pub site.pub --map bridge.vf2map
expect_rc 1 "$VF2CTL" status --store store --pub site.pub     # nothing flashed: refuse to arm
expect_rc 0 "$VF2CTL" flash site.bundle --store store --pub site.pub --map bridge.vf2map
expect_rc 0 "$VF2CTL" status --store store --pub site.pub --json
json_true 'd["load"]["armable"] and d["load"]["slot"] == "A"' || fail "status after first flash: $(cat out.txt)"

sed 's/bridge_pc"/bridge_pc" # revised/' site.toml > site2.toml
expect_rc 0 "$VF2CTL" sign site2.toml --key site.key -o site2.bundle
expect_rc 0 "$VF2CTL" flash site2.bundle --store store --pub site.pub --json
json_true 'd["active"] == "B" and d["generation"] == 2' || fail "second flash: $(cat out.txt)"
expect_rc 0 "$VF2CTL" rollback --store store --pub site.pub
expect_rc 0 "$VF2CTL" status --store store --pub site.pub --json
json_true 'd["load"]["armable"] and d["load"]["slot"] == "A"' || fail "status after rollback: $(cat out.txt)"

# Refusals: unsigned on bridge_pc, a tampered bundle, a bundle with the wrong map, a foreign key.
expect_rc 0 "$VF2CTL" sign site.toml --unsigned -o unsigned.bundle
expect_rc 1 "$VF2CTL" flash unsigned.bundle --store store --pub site.pub
expect_rc 0 "$VF2CTL" flash unsigned.bundle --store simstore --policy warn
sed 's/bridge_pc/bridge_px/' site.bundle > tampered.bundle
expect_rc 1 "$VF2CTL" verify tampered.bundle --pub site.pub
expect_rc 1 "$VF2CTL" flash tampered.bundle --store store --pub site.pub
expect_rc 0 "$VF2MAP" import "$FIX/cloud.xyz" -o other.vf2map
expect_rc 1 "$VF2CTL" flash site.bundle --store store --pub site.pub --map other.vf2map
expect_rc 0 "$VF2CTL" keygen --out stranger
expect_rc 1 "$VF2CTL" verify site.bundle --pub stranger.pub
# Usage errors exit 2; help exits 0.
expect_rc 2 "$VF2CTL" flash
expect_rc 2 "$VF2MAP" import
expect_rc 0 "$VF2CTL" status --help
expect_rc 0 "$VF2MAP" info --help
# The active configuration is still the rolled-back one.
expect_rc 0 "$VF2CTL" status --store store --pub site.pub --json
json_true 'd["load"]["armable"] and d["load"]["slot"] == "A" and d["load"]["fell_back"] is False' || fail "final status: $(cat out.txt)"
echo "walkthrough OK"
