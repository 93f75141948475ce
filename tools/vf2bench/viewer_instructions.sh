#!/usr/bin/env bash
# Instructions per control tick with 0 and with K viewer clients, counted by callgrind (valgrind): the
# machine's load changes wall time and CPU time, not the instructions the tick executes. This machine's
# VM exposes no hardware counters (`perf stat -e instructions`: <not supported>), so callgrind counts.
#   viewer_instructions.sh VF2BENCH OUT.json [ROUNDS] [SLICE_SECONDS]
# Runs `vf2bench viewer` under callgrind (SCHED_OTHER: valgrind serialises the threads, the tick is ~50×
# slower and overruns; what is counted is each tick's work), then takes the inclusive instruction count
# of tick_without_clients and tick_with_clients (one noinline function per condition) over the ticks
# each condition ran (from the benchmark's own JSON). Writes OUT.json.
set -euo pipefail
bench=$1 out=$2 rounds=${3:-3} slice=${4:-4}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
nice valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$bench" viewer --rounds "$rounds" --slice-seconds "$slice" \
  --stall-seconds 0 --priority 0 --json "$tmp/bench.json" > "$tmp/log" 2>&1 || { cat "$tmp/log"; echo "FAIL: vf2bench viewer under callgrind"; exit 1; }
callgrind_annotate --inclusive=yes "$tmp/cg.out" > "$tmp/annotate.txt"
/usr/bin/python3 - "$tmp/annotate.txt" "$tmp/bench.json" "$out" <<'PY'
import json, re, sys
annotate, bench, out = sys.argv[1:4]
ir = {}
for line in open(annotate, encoding="utf-8", errors="replace"):
    m = re.match(r"\s*([\d,]+)\s+(?:\([^)]*\)\s+)?\S*?:?\S*?(tick_without_clients|tick_with_clients)\(", line)
    if m and m.group(2) not in ir:
        ir[m.group(2)] = int(m.group(1).replace(",", ""))
doc = json.load(open(bench))
res = {"schema": "vf2bench-viewer-instructions/1", "tool": "valgrind --tool=callgrind (inclusive Ir)", "machine": doc["machine"],
       "rounds": doc["rounds"], "slice_seconds": doc["slice_seconds"], "clients": doc["clients"]}
for cond, fn in (("no_clients", "tick_without_clients"), ("with_clients", "tick_with_clients")):
    ticks = doc[cond]["ticks"]
    res[cond] = {"ticks": ticks, "instructions": ir.get(fn), "instructions_per_tick": (ir[fn] / ticks) if fn in ir and ticks else None}
a, b = res["no_clients"]["instructions_per_tick"], res["with_clients"]["instructions_per_tick"]
res["ratio_per_tick"] = (b / a) if a and b else None
json.dump(res, open(out, "w"), indent=2)
print(json.dumps(res, indent=2))
if res["ratio_per_tick"] is None:
    sys.exit("FAIL: the tick functions were not found in the callgrind profile")
PY
