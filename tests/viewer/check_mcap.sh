#!/usr/bin/env bash
# The MCAP writer against @mcap/core (tests/viewer/node, installed by tools/scripts/install-deps.sh).
#   check_mcap.sh SAMPLE_EXE WORKDIR full|truncated|corrupt [zstd|none]
set -euo pipefail
exe=$1 dir=$2 what=$3 compression=${4:-zstd}
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -d "$here/node/node_modules/@mcap/core" ] || [ ! -d "$here/node/node_modules/@foxglove/wasm-zstd" ]; then
  echo "FAIL: @mcap/core or @foxglove/wasm-zstd is not installed in $here/node (run tools/scripts/install-deps.sh)"
  exit 1
fi
mkdir -p "$dir"
"$exe" "$dir" "$compression"
case "$what" in
  full) node "$here/node/check_mcap.mjs" full "$dir/sample.mcap" "$dir/sample.expected.json" ;;
  truncated) node "$here/node/check_mcap.mjs" truncated "$dir/cut.mcap" "$dir/sample.expected.json" "$(cat "$dir/cut.min")" ;;
  # The negative control: the same check on a file with one changed byte must fail (exit 1 with FAIL lines).
  corrupt)
    rc=0
    out=$(node "$here/node/check_mcap.mjs" full "$dir/corrupt.mcap" "$dir/sample.expected.json") || rc=$?
    echo "$out"
    if [ "$rc" -eq 1 ] && grep -q '^FAIL' <<<"$out"; then echo "negative control: the check failed, as it must"; exit 0; fi
    echo "negative control FAILED: the check accepted a corrupt file (exit $rc)"; exit 1 ;;
esac
