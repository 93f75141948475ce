#!/usr/bin/env bash
# Re-runs the deterministic (lockstep) runs the README's "Measured" section is written from, keeps what they wrote
# under tools/vf2hil/results/<name>/ with a provenance.json (commit, date, command), then rewrites the README's
# blocks (tools/scripts/readme_figures.py --write). Campaigns, soak, fuzz and benchmarks are long or depend on the
# machine: their results are refreshed by hand with the command in their provenance.json.
#
#   tools/scripts/refresh-results.sh [NAME ...]     NAME: main-job, table-4-1, field-channel, fig-3-24-hole,
#                                                    fig-3-27-speed, fig-3-28-orientation, fig-4-15-kf,
#                                                    fig-4-12-mapping, table-5-8-hfsc, coverage-raster
#                                                    (default: all of them)
# BUILD_DIR (default build/default) holds vf2d and vf2hil.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${BUILD_DIR:-build/default}
all=(main-job table-4-1 field-channel fig-3-24-hole fig-3-27-speed fig-3-28-orientation fig-4-15-kf fig-4-12-mapping
     table-5-8-hfsc coverage-raster)
names=("$@")
(( ${#names[@]} )) || names=("${all[@]}")
commit=$(git rev-parse HEAD)
dirty=""
git diff --quiet HEAD -- core hal drivers rtos_port boards hil tools/vf2d tools/vf2hil config || dirty=" (with uncommitted changes)"
for name in "${names[@]}"; do
  case " ${all[*]} " in *" $name "*) ;; *) echo "refresh-results: unknown name '$name' (one of: ${all[*]})" >&2; exit 2 ;; esac
  out=$(mktemp -d /tmp/vf2-results.XXXXXX)
  if [[ $name == main-job ]]; then
    cmd="vf2d --board sim --scenario ibeam-blast"
    "$build/tools/vf2d/vf2d" --board sim --scenario ibeam-blast --out "$out/run" >"$out/log" 2>&1 || {
      tail -20 "$out/log"; echo "refresh-results: $cmd failed (log: $out/log)" >&2; exit 1; }
    run="$out/run"
  else
    cmd="vf2hil run $name"
    "$build/tools/vf2hil/vf2hil" run "$name" --out "$out" >"$out/log" 2>&1 || {
      tail -20 "$out/log"; echo "refresh-results: $cmd failed (log: $out/log)" >&2; exit 1; }
    run="$out/$name"
  fi
  dest=tools/vf2hil/results/$name
  mkdir -p "$dest"
  # The run's own paths (telemetry CSV) say nothing about the result: left out, the rest copied unchanged.
  /usr/bin/python3 - "$run/summary.json" "$dest/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
s.pop("telemetry_csv", None)
open(sys.argv[2], "w").write(json.dumps(s, indent=2) + "\n")
EOF
  [[ -f $run/report.md ]] && cp "$run/report.md" "$dest/report.md"
  [[ -f $run/coverage.png ]] && cp "$run/coverage.png" "$dest/coverage.png"  # coverage-raster's unblasted areas
  cat >"$dest/provenance.json" <<EOF
{
  "commit": "$commit",
  "date": "$(date -u +%Y-%m-%d)",
  "command": "$cmd",
  "note": "lockstep: every figure but wall_s and the step_*_us times is the same on any machine$dirty"
}
EOF
  echo "refresh-results: $name → $dest ($(/usr/bin/python3 -c "import json;print('passed' if json.load(open('$dest/summary.json'))['passed'] else 'FAILED')"))"
  rm -rf "$out"
done
/usr/bin/python3 tools/scripts/readme_figures.py --write
