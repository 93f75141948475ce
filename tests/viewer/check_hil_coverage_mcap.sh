#!/usr/bin/env bash
# Issue 20 in the recording: `vf2hil run coverage-raster --quick` and `restricted-panel --quick` write
# view.mcap; @mcap/core reads back the /vf2/coverage pictures (per-voxel status as colours, the restricted
# points in theirs) and /vf2/state's coverage and interlock figures (tests/viewer/node/check_mcap.mjs).
# Negative control: the coverage check against a summary.json claiming one voxel more must fail.
#   check_hil_coverage_mcap.sh WORKDIR VF2HIL
set -euo pipefail
dir=$1 vf2hil=$2
here=$(cd "$(dirname "$0")" && pwd)
[ -d "$here/node/node_modules/@foxglove/wasm-zstd" ] || { echo "FAIL: the MCAP checker is not installed in $here/node (run tools/scripts/install-deps.sh)"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir"
for scenario in coverage-raster restricted-panel; do
  out=$("$vf2hil" run "$scenario" --quick --out "$dir" 2>&1) || { echo "$out"; echo "FAIL: vf2hil run $scenario failed"; exit 1; }
  echo "$out" | grep -E "MCAP" || true
done
node "$here/node/check_mcap.mjs" coverage "$dir/coverage-raster/view.mcap" "$dir/coverage-raster/summary.json"
node "$here/node/check_mcap.mjs" restricted "$dir/restricted-panel/view.mcap" "$dir/restricted-panel/summary.json"
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); s["blast_voxels"]+=1; json.dump(s,open(sys.argv[2],"w"))' \
  "$dir/coverage-raster/summary.json" "$dir/wrong-summary.json"
if node "$here/node/check_mcap.mjs" coverage "$dir/coverage-raster/view.mcap" "$dir/wrong-summary.json" >"$dir/negative.txt"; then
  cat "$dir/negative.txt"; echo "FAIL: negative control: the check passed against a summary with one voxel more"; exit 1
fi
grep FAIL "$dir/negative.txt"
echo "ok   negative control: one voxel more in summary.json fails the check"
