#!/usr/bin/env bash
# A real run recorded to MCAP and read back by @mcap/core: the message count the recorder reports, every
# channel, JSON throughout, the foxglove schemas, and the scenario's e-stop in the log channel.
#   check_recording.sh WORKDIR CMD...   (CMD writes WORKDIR/run.mcap and prints "(N messages,")
set -euo pipefail
dir=$1; shift
here=$(cd "$(dirname "$0")" && pwd)
[ -d "$here/node/node_modules/@mcap/core" ] || { echo "FAIL: @mcap/core is not installed in $here/node (run tools/scripts/install-deps.sh)"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
out=$("$@" 2>&1) || { echo "$out"; echo "FAIL: the run failed"; exit 1; }
echo "$out" | tail -5
n=$(sed -n 's/.*MCAP recording .*(\([0-9]*\) messages,.*/\1/p' <<<"$out")
[ -n "$n" ] || { echo "FAIL: the run printed no MCAP recording line"; exit 1; }
node "$here/node/check_mcap.mjs" recording "$dir/run.mcap" "$n" "e-stop pressed"
