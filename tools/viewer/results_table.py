#!/usr/bin/python3
"""The measured figures of tools/viewer/README.md, written from the results files (never typed):

  results_table.py RESULTS_DIR            print the README's block (between the results markers)
  results_table.py RESULTS_DIR README     exit 1 when README's block differs from it (the CTest)
  results_table.py RESULTS_DIR README --write   replace README's block with it

RESULTS_DIR (tools/vf2bench/results) holds what `vf2bench viewer` and viewer_instructions.sh wrote:
viewer-ratio.json (0 vs 4 clients, pinned, paired slices), viewer-ratio-control.json (the same with
--burn-us: the negative control), viewer-instructions.json (callgrind), viewer-memory.json and .csv (the
stalled client over 10 minutes), viewer-memory-control.json (the same with an unbounded-like queue).
A figure that was not measured is printed as "not measured", never as 0.
"""
import csv
import json
import os
import sys

BEGIN, END = "<!-- results: tools/viewer/results_table.py -->", "<!-- /results -->"
RATIO_TARGET = 1.1
GROWTH_LIMIT_MIB = 2.0  # RSS growth after the first minute that still counts as flat


def load(d, name):
    p = os.path.join(d, name)
    if not os.path.exists(p):
        return None
    with open(p, encoding="utf-8") as f:
        return json.load(f)


def num(v, fmt="{:.1f}"):
    return "not measured" if v is None else fmt.format(v)


def ratio_rows(doc, label):
    if doc is None:
        return [f"| {label} | not measured | | | | | |"]
    pr = doc["paired"]
    rows = []
    for key, what in (("wall_p999", "wall p99.9"), ("wall_p99", "wall p99"), ("wall_p50", "wall p50"),
                      ("cpu_p999", "CPU p99.9"), ("cpu_p50", "CPU p50")):
        kind, pct = key.split("_")
        field = {"p999": "p999", "p99": "p99", "p50": "p50"}[pct]
        a = doc["no_clients"][f"{kind}_us"][field]
        b = doc["with_clients"][f"{kind}_us"][field]
        p = pr[key]
        med = None if p is None else p["median_ratio"]
        higher = "" if p is None else f"{p['pairs_with_clients_higher']} of {p['pairs']}"
        spread = "" if p is None else f"{p['min_ratio']:.2f} – {p['max_ratio']:.2f}"
        rows.append(f"| {label}: {what} | {num(a)} µs | {num(b)} µs | {num(med, '{:.3f}')} | {spread} | {higher} |")
    return rows


def verdict(v, limit):
    if v is None:
        return "not measured"
    return f"**met** ({v:.3f} ≤ {limit})" if v <= limit else f"**NOT met** ({v:.3f} > {limit}, {v / limit:.2f}× the limit)"


def block(d):
    ratio, control = load(d, "viewer-ratio.json"), load(d, "viewer-ratio-control.json")
    ins, mem, memc = load(d, "viewer-instructions.json"), load(d, "viewer-memory.json"), load(d, "viewer-memory-control.json")
    out = [BEGIN, ""]
    if ratio is not None:
        out.append(f"Tick with 0 vs {ratio['clients']} clients: {ratio['rounds']} pairs of {ratio['slice_seconds']:g} s slices, control thread "
                   f"on CPU {ratio['rt_cpu']}, viewer and clients on CPU {ratio['viewer_cpu']}, {ratio['sched']} "
                   f"(`{ratio['machine']}`). Per tick, in the task: wall time and the control thread's own CPU time. "
                   "Pooled percentiles; the ratio is the median over the pairs of (with / without).")
        out.append("")
    out.append("| condition: figure | 0 clients (pooled) | with clients (pooled) | paired median ratio | ratio range over the pairs | pairs with clients higher |")
    out.append("|---|---|---|---|---|---|")
    out += ratio_rows(ratio, "viewer")
    out += ratio_rows(control, f"NEGATIVE CONTROL (+{control['burn_us']:g} µs per tick with clients)" if control else "negative control")
    out.append("")
    r = None if ratio is None or ratio["paired"]["wall_p999"] is None else ratio["paired"]["wall_p999"]["median_ratio"]
    c = None if control is None or control["paired"]["wall_p999"] is None else control["paired"]["wall_p999"]["median_ratio"]
    out.append(f"- Target p99.9 ratio ≤ {RATIO_TARGET} (paired median, wall time): {verdict(r, RATIO_TARGET)}; the negative control "
               f"{'must miss it' if c is None else ('misses it, as it must' if c > RATIO_TARGET else 'MEETS it: the measurement cannot see that cost')}"
               f" ({num(c, '{:.3f}')}).")
    if ratio is not None:
        out.append(f"- Overruns: {ratio['no_clients']['overruns']} of {ratio['no_clients']['ticks']} ticks without clients, "
                   f"{ratio['with_clients']['overruns']} of {ratio['with_clients']['ticks']} with; "
                   f"{ratio['with_clients']['bytes_read'] / 1e6:.1f} MB read by the clients.")
    if ins is not None:
        a, b = ins["no_clients"]["instructions_per_tick"], ins["with_clients"]["instructions_per_tick"]
        out.append(f"- Instructions per tick (callgrind, {ins['rounds']} pairs of {ins['slice_seconds']:g} s): {num(a, '{:,.0f}')} without clients, "
                   f"{num(b, '{:,.0f}')} with {ins['clients']}: ratio {num(ins['ratio_per_tick'], '{:.4f}')}.")
    else:
        out.append("- Instructions per tick: not measured.")
    if mem is not None:
        s = mem["stalled_client"]
        out.append(f"- Memory with a client that never reads ({s['seconds']} s, queue {s['queue_kib']} KiB, a new stalled client whenever the "
                   f"server drops one: {s['stalled_clients_connected']} connected, {s['clients_dropped']} dropped, {s['frames_dropped']:,} frames dropped): "
                   f"RSS {s['rss_first_mib']:.1f} MiB at 1 s, {s['rss_at_ref_mib']:.1f} MiB at {s['ref_s']:.0f} s, {s['rss_last_mib']:.1f} MiB at the end "
                   f"(max {s['rss_max_mib']:.1f}): growth after {s['ref_s']:.0f} s {s['growth_after_ref_mib']:+.2f} MiB — "
                   f"{'**flat**' if s['growth_after_ref_mib'] <= GROWTH_LIMIT_MIB else '**NOT flat**'} (limit {GROWTH_LIMIT_MIB:g} MiB); "
                   "samples every second in `tools/vf2bench/results/viewer-memory.csv`.")
        samples = os.path.join(d, "viewer-memory.csv")
        if os.path.exists(samples):
            with open(samples, encoding="utf-8") as f:
                rows = list(csv.DictReader(f))
            marks = [r for r in rows if int(float(r["t_s"])) in (1, 60, 120, 180, 300, 420, 540, 600)]
            out.append("  RSS (MiB) at " + ", ".join(f"{int(float(r['t_s']))} s {float(r['rss_mib']):.1f}" for r in marks) + ".")
    else:
        out.append("- Memory with a client that never reads: not measured.")
    if memc is not None:
        s = memc["stalled_client"]
        out.append(f"- Memory negative control (queue {s['queue_kib'] // 1024} MiB, i.e. practically unbounded, {s['seconds']} s): "
                   f"growth after {s['ref_s']:.0f} s {s['growth_after_ref_mib']:+.1f} MiB, max {s['rss_max_mib']:.1f} MiB — "
                   f"{'grows, as it must' if s['growth_after_ref_mib'] > GROWTH_LIMIT_MIB else 'does NOT grow: the check cannot see a leak'}.")
    out += ["", END]
    return "\n".join(out)


def main():
    d = sys.argv[1]
    text = block(d)
    if len(sys.argv) == 2:
        print(text)
        return 0
    readme = sys.argv[2]
    with open(readme, encoding="utf-8") as f:
        content = f.read()
    if BEGIN not in content or END not in content:
        print(f"results_table: FAIL: {readme} has no results block ({BEGIN} ... {END})")
        return 1
    head, rest = content.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    new = head + text + tail
    if "--write" in sys.argv[3:]:
        with open(readme, "w", encoding="utf-8") as f:
            f.write(new)
        return 0
    if new != content:
        print(f"results_table: FAIL: the figures in {readme} are not those of {d}; run: tools/viewer/results_table.py {d} {readme} --write")
        return 1
    print(f"results_table: ok: {readme}'s figures are those of {d}")
    return 0


if __name__ == "__main__":  # also imported by tools/scripts/readme_figures.py for the top-level README
    sys.exit(main())
