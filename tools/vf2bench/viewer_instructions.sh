#!/usr/bin/env bash
# Instructions per control tick with 0 and with K viewer clients, counted by callgrind (valgrind): the
# machine's load changes wall time and CPU time, not the instructions the tick executes. This machine's
# VM exposes no hardware counters (`perf stat -e instructions`: <not supported>), so callgrind counts.
#   viewer_instructions.sh VF2BENCH OUT.json [ROUNDS] [SLICE_SECONDS]
# Runs `vf2bench viewer` under callgrind twice (SCHED_OTHER: valgrind serialises the threads, the tick is
# ~50× slower and overruns; what is counted is each tick's work), each time collecting only inside one
# condition's tick function and everything it calls (--collect-atstart=no --toggle-collect=FN:
# tick_without_clients, tick_with_clients — one noinline function per condition), and divides the total by
# the ticks that condition ran (from the benchmark's own JSON). Writes OUT.json.
set -euo pipefail
bench=$1 out=$2 rounds=${3:-2} slice=${4:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for fn in tick_without_clients tick_with_clients; do
  nice valgrind --tool=callgrind --collect-atstart=no "--toggle-collect=*${fn}(*" --callgrind-out-file="$tmp/$fn.out" \
    "$bench" viewer --rounds "$rounds" --slice-seconds "$slice" --stall-seconds 0 --priority 0 --json "$tmp/$fn.json" > "$tmp/$fn.log" 2>&1 ||
    { cat "$tmp/$fn.log"; echo "FAIL: vf2bench viewer under callgrind ($fn)"; exit 1; }
done
/usr/bin/python3 - "$tmp" "$out" <<'PY'
import json, re, sys
tmp, out = sys.argv[1:3]
res = {"schema": "vf2bench-viewer-instructions/2", "tool": "valgrind --tool=callgrind --collect-atstart=no --toggle-collect=FN (Ir inside FN and its callees)"}
for cond, fn in (("no_clients", "tick_without_clients"), ("with_clients", "tick_with_clients")):
    doc = json.load(open(f"{tmp}/{fn}.json"))
    res.update({"machine": doc["machine"], "rounds": doc["rounds"], "slice_seconds": doc["slice_seconds"], "clients": doc["clients"]})
    total = None
    for line in open(f"{tmp}/{fn}.out", encoding="utf-8", errors="replace"):
        m = re.match(r"(?:summary|totals):\s+(\d+)", line)
        if m:
            total = int(m.group(1))
    ticks = doc[cond]["ticks"]
    res[cond] = {"ticks": ticks, "instructions": total, "instructions_per_tick": (total / ticks) if total and ticks else None}
a, b = res["no_clients"]["instructions_per_tick"], res["with_clients"]["instructions_per_tick"]
res["ratio_per_tick"] = (b / a) if a and b else None
json.dump(res, open(out, "w"), indent=2)
print(json.dumps(res, indent=2))
if res["ratio_per_tick"] is None or min(a, b) < 1000:
    sys.exit("FAIL: the tick functions' instructions were not collected (fewer than 1000 per tick)")
PY
