#!/usr/bin/env python3
"""The figures of `vf2bench step --json` in core/README-field.md, rendered from the results file.

    render_step_results.py RESULTS.json README.md            rewrite the block between the markers
    render_step_results.py --check RESULTS.json README.md    exit 1 when the block differs from a fresh
                                                             rendering, or the results are inconsistent

The block lies between `<!-- vf2bench step results: begin -->` and `<!-- ... end -->`. Nothing in it is
typed by hand: tables, the bound against the worst observed, and every issue-#21 target with met/missed and
its ratio come from the JSON. --check also checks the file itself: every answer equal to ours (0
mismatches), no allocation inside a timed tick, no observed work above the load-time bound.
"""
import json
import sys

BEGIN = "<!-- vf2bench step results: begin -->"
END = "<!-- vf2bench step results: end -->"


def num(x, digits=2):
    if x is None:
        return "not measured"
    if isinstance(x, int) or (isinstance(x, float) and x.is_integer() and abs(x) >= 1000):
        return f"{int(x):,}"
    if abs(x) >= 100:
        return f"{x:,.0f}"
    return f"{x:.{digits}f}"


def consistency(doc):
    errors = []
    res = doc["results"]
    for row in res["rows"] + res["floor"] + res["queries"]:
        if row.get("allocs", 0) != 0:
            errors.append(f"{row.get('kind', 'step')} {row['method']} {row['points']}: {row['allocs']} allocations")
        if row.get("mismatches_vs_ours", 0) != 0:
            errors.append(f"{row['kind']} {row['method']} {row['points']}: {row['mismatches_vs_ours']} mismatches")
    for row in res["rows"] + res["floor"]:
        if row.get("tail", {}).get("retime_mismatches", 0) != 0:
            errors.append(f"step {row['method']} {row['points']}: {row['tail']['retime_mismatches']} re-timed ticks "
                          "with other bits (the step is not deterministic)")
    for b in res["bounds"]:
        worst = max(b["random_tick_max_visited"], b["replay_tick_max_visited"], b.get("search_tick_sum_visited", 0))
        if worst > b["tick_bound"]:
            errors.append(f"bound at {b['points']}: {worst} visited > bound {b['tick_bound']}")
        for c in b["capsules"]:
            seen = max(c["random_max_visited"], c["replay_max_visited"], c.get("search_max_visited", 0))
            if seen > c["bound"] + 1:
                errors.append(f"bound at {b['points']} {c['capsule']}: {seen} visited > bound {c['bound']} + 1")
    return errors


def render(doc):
    res = doc["results"]
    out = []
    out.append(f"From `tools/vf2bench/results/step.json` (`{doc['command']}`, commit `{doc['commit'][:10]}`, "
               f"{doc['machine']}). Step and floor rows: {res['clock']} clock "
               f"({num(res['clock_overhead_us'], 3)} µs per reading, "
               f"{'subtracted: read outside the tight wall readings' if res.get('clock_overhead_subtracted') else 'inside every time'}); "
               "replay/random rows: "
               f"{res['query_clock']} clock, ticks during which the thread was switched out left out and counted; "
               "brute force there on the thread CPU clock.")
    out.append("")
    out.append("| kind | method | points | ticks (left out) | p50 µs | p99 µs | p99.9 µs | points visited p50 / max / slow | nodes p50 / max | mismatches |")
    out.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for kind, rows in (("floor", res["floor"]), ("step", res["rows"]), (None, res["queries"])):
        for r in rows:
            k = r.get("kind", kind or "step")
            ticks = f"{r['ticks']:,}" + (f" ({r['switched_out_ticks_left_out']})" if "switched_out_ticks_left_out" in r else "")
            out.append(f"| {k} | {r['method']} | {r['points']:,} | {ticks} | {num(r['p50_us'])} | {num(r['p99_us'])} | "
                       f"{num(r['p999_us'])} | {num(r['p50_visited'], 0)} / {r['max_visited']:,} / {num(r['slow_visited'], 0)} | "
                       f"{num(r['p50_nodes'], 0)} / {r['max_nodes']:,} | {r.get('mismatches_vs_ours', '')} |")
    tails = [r for r in res["floor"] + res["rows"] if "tail" in r]
    if tails:
        out.append("")
        out.append("The tails told apart (step and floor rows): per tick the wall clock (vDSO) read tight around the step, "
                   "the thread's CPU time read around those readings, and its context switches (getrusage). A tick is "
                   "the machine's when the thread was switched out or lost more than 1 µs of wall time off its CPU; "
                   "\"quiet\" is p99.9 over the other ticks; \"more work\" counts tail ticks with more points or nodes "
                   "than the row's p99; \"re-timed\": a copy of the controller taken before the tick steps again with the same input "
                   "right after (the same work and the same bits, warm caches), and the tail ticks whose re-time is below "
                   "the row's p99 are counted (their first time was transient, not the work).")
        out.append("")
        out.append("| kind | method | points | p99.9 µs | wall p50 / p99.9 µs | CPU p50 / p99.9 µs | switched / lost ticks | quiet p99.9 µs | tail ticks: machine's / more work / re-timed below p99 | tail re-time p50 µs | tail CPU ÷ wall |")
        out.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in tails:
            t = r["tail"]
            k = r.get("kind", "floor" if r in res["floor"] else "step")
            out.append(f"| {k} | {r['method']} | {r['points']:,} | {num(r['p999_us'])} | {num(t['wall_p50_us'])} / "
                       f"{num(t['wall_p999_us'])} | {num(t['cpu_p50_us'])} / {num(t['cpu_p999_us'])} | "
                       f"{t['switched_ticks']:,} / {t['lost_ticks']:,} | {num(t['quiet_p999_us'])} | "
                       f"{t['tail_ticks']:,}: {t['tail_machine']:,} / {t['tail_more_work']:,} / {t['tail_retime_ordinary']:,} | "
                       f"{num(t['tail_retime_p50_us'])} | {num(t['tail_cpu_over_wall'])} |")
    out.append("")
    out.append("The load-time visit bound (points per tick) against the worst observed: random poses, the raster, and "
               "the worst-case search (per capsule, summed over the capsules +1 each like the bound); the worst-case "
               "tick it implies (floor p99.9 + bound × brute force's time per point):")
    out.append("")
    out.append("| points | bound per tick | whole-grid windows (before) | search Σ | random | raster | bound ÷ search | bound ÷ random | implied worst tick µs |")
    out.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for b in res["bounds"]:
        before = sum(c.get("window_bound_whole_grid", 0) + 1 for c in b["capsules"])
        out.append(f"| {b['points']:,} | {b['tick_bound']:,} | {before:,} | {b.get('search_tick_sum_visited', 0):,} | "
                   f"{b['random_tick_max_visited']:,} | {b['replay_tick_max_visited']:,} | "
                   f"{num(b.get('bound_over_search_worst'), 1)}× | {num(b['bound_over_random_worst'], 1)}× | "
                   f"{num(b['implied_worst_tick_us'], 1)} |")
    out.append("")
    out.append("Per capsule (bound before → now / search / random / raster):")
    out.append("")
    for b in res["bounds"]:
        caps = "; ".join(f"{c['capsule']} {c.get('window_bound_whole_grid', 0):,} → {c['bound']:,} / "
                         f"{c.get('search_max_visited', 0):,} / {c['random_max_visited']:,} / {c['replay_max_visited']:,}"
                         for c in b["capsules"])
        out.append(f"* {b['points']:,} points: {caps}")
    out.append("")
    out.append("Targets of issue #21 (as evaluated by vf2bench from this file):")
    out.append("")
    for t in doc["targets"]:
        v, lim = t["value"], t["limit"]
        # The factor between the value and the limit, > 1: how far it is missed, or the margin it is met by.
        factor = (v / lim if t["comparison"] == "<=" else lim / v) if v and lim else None
        if factor is not None and t["met"]:
            factor = 1.0 / factor
        state = (f"**met** (margin {num(factor)}×)" if t["met"] else f"**missed** by {num(factor)}×")
        out.append(f"* {t['name']}: {num(v)} {t['unit']} (target {t['comparison']} {num(lim)}) — {state}")
    return "\n".join(out) + "\n"


def main(argv):
    check = "--check" in argv
    args = [a for a in argv if a != "--check"]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    with open(args[0], encoding="utf-8") as f:
        doc = json.load(f)
    with open(args[1], encoding="utf-8") as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        print(f"{args[1]}: the markers {BEGIN} / {END} are missing", file=sys.stderr)
        return 1
    head, rest = text.split(BEGIN, 1)
    old, tail = rest.split(END, 1)
    block = "\n" + render(doc)
    if check:
        errors = consistency(doc)
        if old != block:
            errors.append(f"{args[1]}: the step results block differs from {args[0]} "
                          f"(re-run tools/vf2bench/render_step_results.py {args[0]} {args[1]})")
        for e in errors:
            print("FAIL:", e)
        if errors:
            return 1
        print("ok: the README block matches the results file, and the file is consistent")
        return 0
    with open(args[1], "w", encoding="utf-8") as f:
        f.write(head + BEGIN + block + END + tail)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
