#!/bin/sh
# vf2d --board bridge_pc as a technician meets it on this machine (no serial port, no CAN, no Falcon):
# --config is refused without the development override; --check names every device and exits 1;
# the daemon refuses a map that is not the configuration's. Usage: vf2d_site.sh VF2D CONFIG_DIR
set -u
VF2D=$1
CONFIG=$2
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; cat "$W/out"; exit 1; }
sed 's|^port = "/dev/ttyUSB0".*|port = "/dev/ttyNOPE"|' "$CONFIG/bridge_pc.toml" >"$W/bench.toml"

"$VF2D" --board bridge_pc --config "$W/bench.toml" --no-status >"$W/out" 2>&1; rc=$?
[ $rc -eq 1 ] || fail "--config without --dev-unsigned-config: exit $rc, expected 1"
grep -q "is an unsigned configuration: refused on the bridge PC" "$W/out" || fail "no refusal message"

"$VF2D" --board bridge_pc --config "$W/bench.toml" --check >"$W/out" 2>&1; rc=$?
[ $rc -eq 1 ] || fail "--check with no devices: exit $rc, expected 1"
grep -q "^robot link /dev/ttyNOPE (38400 baud): FAILED: /dev/ttyNOPE: no such serial port" "$W/out" || fail "serial port not named"
grep -q "^safety node 16 on CAN interface can0: FAILED: " "$W/out" || fail "CAN interface not named"
grep -q "^Falcon (USB, first found): FAILED: no Novint Falcon" "$W/out" || fail "Falcon not named"
grep -q "^vf2d --check: NOT all devices ready" "$W/out" || fail "no verdict line"

"$VF2D" --board bridge_pc --no-status >"$W/out" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "neither --store nor --config: exit $rc, expected 2"
echo "vf2d site checks passed"
