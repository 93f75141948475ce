#!/bin/sh
# A real bridge_pc session on this machine (no devices: it stays in EStopLatched while the device keeper
# retries each one), stopped by SIGTERM after 3 s: the session folder has vf2d.log and summary.json naming
# the build (vf2_version, commit, build_type) and the session's telemetry segments, each segment names the
# build in its first line, and `vf2hil plot SESSION` draws it (when python3-matplotlib is there).
# Usage: vf2d_session_plot.sh VF2D VF2MAP VF2HIL CONFIG_DIR
set -u
VF2D=$1
VF2MAP=$2
VF2HIL=$3
CONFIG=$4
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail() { echo "FAIL: $*"; cat "$W/out"; exit 1; }
sed 's|^port = "/dev/ttyUSB0".*|port = "/dev/ttyNOPE"|' "$CONFIG/bridge_pc.toml" >"$W/bench.toml"
"$VF2MAP" gen --points 20000 -o "$W/bridge.vf2map" >/dev/null || fail "vf2map gen"
"$VF2D" --board bridge_pc --config "$W/bench.toml" --dev-unsigned-config --map "$W/bridge.vf2map" \
  --telemetry-dir "$W/tel" --no-status >"$W/out" 2>&1 &
pid=$!
sleep 3
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 0 ] || fail "vf2d after SIGTERM: exit $rc, expected 0"
version=$("$VF2D" --version)
grep -q "^vf2d: $version\$" "$W/out" || fail "the log does not name the build ($version)"
grep -q "^vf2d: robot link /dev/ttyNOPE: cannot open: /dev/ttyNOPE: no such serial port.* (retrying every 500 ms)\$" "$W/out" \
  || fail "the device keeper did not name the missing port"
session=$(ls -d "$W"/tel/session-*)
[ -f "$session/summary.json" ] || fail "no summary.json"
grep -q '"vf2_version": "' "$session/summary.json" || fail "summary.json has no vf2_version"
grep -q '"build_type": "' "$session/summary.json" || fail "summary.json has no build_type"
# Coverage (issue 20): the generated map's web face is `blast`, so the site builds its coverage voxels; the
# unsigned development session never opens the valve, so nothing is blasted (0 %, measured, not null).
grep -q '"coverage_voxels": [1-9][0-9]*,' "$session/summary.json" || fail "summary.json: no coverage voxels from the map's blast points"
grep -q '"coverage_percent": 0.000,' "$session/summary.json" || fail "summary.json: coverage_percent is not 0.000 without blasting"
grep -q "blast voxels for coverage" "$session/vf2d.log" || fail "vf2d.log does not name the coverage voxels"
seg=$(sed -n 's/.*"telemetry_segments": \["\([^"]*\)".*/\1/p' "$session/summary.json")
[ -n "$seg" ] || fail "summary.json lists no telemetry segment"
[ "$(head -1 "$W/tel/$seg")" = "# $version" ] || fail "segment $seg does not name the build: $(head -1 "$W/tel/$seg")"
sed -n 2p "$W/tel/$seg" | grep -q '^time_ns,' || fail "segment $seg: no CSV header after the build line"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  "$VF2HIL" plot "$session" --out "$W/plot" >"$W/out" 2>&1 || fail "vf2hil plot SESSION failed"
  [ -s "$W/plot/joints_run.png" ] || fail "no joints_run.png"
fi
echo "bridge_pc session recorded, named and plotted"
