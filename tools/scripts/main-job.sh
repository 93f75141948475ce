#!/usr/bin/env bash
# The main job in one command on a fresh Debian 12 machine: install the dependencies, build the daemon,
# run the I-beam blasting scenario on the sim board. Extra arguments go to vf2d (e.g. --quick, --out DIR).
# Output: a run folder runs/ibeam-blast-<UTC time>/ under the current folder (summary.json,
# telemetry.csv.gz), unless --out DIR is given. The run is paced at 1 kHz of wall time (--realtime) and
# shown live: vf2d prints the operator page's URL (http://127.0.0.1:8080/; VF2_VIEW_PORT=N picks another
# port, VF2_VIEW_PORT=0 runs it lockstep without the view, as fast as the host goes).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bash "$root/tools/scripts/install-deps.sh"
(cd "$root" && cmake --preset default >/dev/null && cmake --build build/default --target vf2d -j"$(nproc)")
port="${VF2_VIEW_PORT:-8080}"
view=()
if [ "$port" != "0" ]; then view=(--view-port "$port" --realtime); fi
exec "$root/build/default/tools/vf2d/vf2d" --board sim --scenario ibeam-blast "${view[@]}" "$@"
