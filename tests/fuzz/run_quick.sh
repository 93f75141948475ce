#!/bin/sh
# Quick fuzz run: builds every libFuzzer target and runs each for FUZZ_SECONDS (default 30) seconds, then
# prints a table of executions, exec/s, coverage (cov = covered edges, ft = features) and corpus size per
# target. Exits non-zero when any target crashed, hung, leaked or hit a sanitizer report (the reproducer
# is then in $BUILD_DIR/fuzz-out/artifacts/<target>/; copy it to tests/fuzz/regressions/<target>/).
#
# Usage: tests/fuzz/run_quick.sh [SECONDS]   (SECONDS per target; default $FUZZ_SECONDS, else 30)
# Environment: FUZZ_SECONDS (30), BUILD_DIR (build/fuzz), FUZZ_TARGETS (all seven), FUZZ_BUILD=0 to skip
# the configure/build step, FUZZ_JOBS (2, for the build). ccache is used for the build when installed.
set -u
case "${1:-}" in
  '') ;;
  *[!0-9]*|0) echo "usage: $0 [SECONDS per target, a positive integer]" >&2; exit 2 ;;
  *) FUZZ_SECONDS=$1 ;;
esac
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${FUZZ_SECONDS:-30}
build=${BUILD_DIR:-$root/build/fuzz}
targets=${FUZZ_TARGETS:-"line_protocol falcon_protocol canopen config point_import map_file flash_store"}
jobs=${FUZZ_JOBS:-2}

if [ "${FUZZ_BUILD:-1}" != 0 ]; then
  if [ ! -f "$build/build.ninja" ]; then
    launcher=""
    command -v ccache >/dev/null 2>&1 && launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
    cmake -S "$root" -B "$build" -G Ninja $launcher -DCMAKE_TOOLCHAIN_FILE="$root/toolchain/x86_64-linux-gnu.cmake" \
      -DCMAKE_CXX_COMPILER=clang++ -DVF2_FUZZ=ON -DVF2_BUILD_TESTS=ON -DVF2_BUILD_BENCHMARKS=OFF \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" || exit 2
  fi
  set --
  for t in $targets; do set -- "$@" "fuzz_$t"; done
  cmake --build "$build" --target "$@" -j"$jobs" || exit 2
fi

out="$build/fuzz-out"
mkdir -p "$out"
table="$out/summary.txt"
printf '%-16s %12s %10s %8s %8s %8s %s\n' target executions exec/s cov ft corpus result > "$table"
failed=0
for t in $targets; do
  bin="$build/tests/fuzz/fuzz_$t"
  work="$out/corpus/$t"        # grows; the seeds in tests/fuzz/corpus/ stay untouched
  art="$out/artifacts/$t/"
  mkdir -p "$work" "$art"
  dict=""
  [ -f "$here/dict/$t.dict" ] && dict="-dict=$here/dict/$t.dict"
  log="$out/$t.log"
  # -timeout: an input taking longer is a hang (generous: the CI machine is shared);
  # -rss_limit_mb: unbounded allocation from a hostile size field is a finding, not a slow run.
  "$bin" -max_total_time="$seconds" -print_final_stats=1 -timeout=25 -rss_limit_mb=2048 \
    -artifact_prefix="$art" $dict "$work" "$here/corpus/$t" > "$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -1)
  cov=$(printf '%s\n' "$last" | sed -n 's/.*cov: \([0-9]*\).*/\1/p')
  ft=$(printf '%s\n' "$last" | sed -n 's/.* ft: \([0-9]*\).*/\1/p')
  corp=$(printf '%s\n' "$last" | sed -n 's/.* corp: \([0-9]*\).*/\1/p')
  result=ok
  if [ "$rc" -ne 0 ]; then
    result="FAILED (rc $rc, see $log)"
    failed=1
  fi
  printf '%-16s %12s %10s %8s %8s %8s %s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result" >> "$table"
done
echo "fuzz quick run: ${seconds} s per target"
cat "$table"
exit $failed
