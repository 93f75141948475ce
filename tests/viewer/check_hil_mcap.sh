#!/usr/bin/env bash
# Every `vf2hil run` writes DIR/NAME/view.mcap: one real run, its recording read back by @mcap/core —
# the recorder's message count, per channel the count against the run's ticks (summary.json), contents.
#   check_hil_mcap.sh WORKDIR VF2HIL SCENARIO MAP_POINTS
set -euo pipefail
dir=$1 vf2hil=$2 scenario=$3 points=$4
here=$(cd "$(dirname "$0")" && pwd)
[ -d "$here/node/node_modules/@foxglove/wasm-zstd" ] || { echo "FAIL: the MCAP checker is not installed in $here/node (run tools/scripts/install-deps.sh)"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir"
out=$("$vf2hil" run "$scenario" --quick --out "$dir" 2>&1) || { echo "$out"; echo "FAIL: vf2hil run $scenario failed"; exit 1; }
echo "$out" | grep -E "MCAP|ticks" || true
n=$(sed -n 's/.*MCAP recording .*(\([0-9]*\) messages,.*/\1/p' <<<"$out")
[ -n "$n" ] || { echo "FAIL: vf2hil printed no MCAP recording line with a message count"; exit 1; }
node "$here/node/check_mcap.mjs" recording "$dir/$scenario/view.mcap" "$n"
node "$here/node/check_mcap.mjs" run "$dir/$scenario/view.mcap" "$dir/$scenario/summary.json" "$points"
