#!/usr/bin/env bash
# The main job in one command on a fresh Debian 12 machine: install the dependencies, build the daemon,
# run the I-beam blasting scenario on the sim board. Extra arguments go to vf2d (e.g. --quick, --out DIR).
# Output: a run folder runs/ibeam-blast-<UTC time>/ under the current folder (summary.json,
# telemetry.csv.gz), unless --out DIR is given.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bash "$root/tools/scripts/install-deps.sh"
(cd "$root" && cmake --preset default >/dev/null && cmake --build build/default --target vf2d -j"$(nproc)")
exec "$root/build/default/tools/vf2d/vf2d" --board sim --scenario ibeam-blast "$@"
