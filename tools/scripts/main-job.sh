#!/usr/bin/env bash
# The main job in one command on a fresh Debian 12 machine: install the dependencies, build the daemon,
# run the I-beam blasting scenario on the sim board. Extra arguments go to vf2d (e.g. --quick, --out DIR).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="$(pwd)"
bash "$root/tools/scripts/install-deps.sh"
(cd "$root" && cmake --preset default >/dev/null && cmake --build build/default --target vf2d -j"$(nproc)")
case " $* " in
  *" --out "*) exec "$root/build/default/tools/vf2d/vf2d" --board sim --scenario ibeam-blast "$@" ;;
  *) exec "$root/build/default/tools/vf2d/vf2d" --board sim --scenario ibeam-blast --out "$out" "$@" ;;
esac
