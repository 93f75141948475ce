#!/usr/bin/env python3
"""CTest vf2bench_all_quick: runs `vf2bench all --quick --json FILE` and checks the document's shape.

Usage: check_all_json.py VF2BENCH JSON_PATH

Checked: exit code 0, the file parses as JSON, the schema tag, every suite benchmark (kin, step, loop,
link, mapload) present without an error and with non-empty results, every target well formed and
listed again at the top level, and the key numbers present and finite. No timing is checked: the
machine is shared, and speed is reported, not asserted.
"""
import json
import math
import subprocess
import sys

SECTIONS = ["kin", "step", "loop", "link", "mapload"]


def fail(msg):
    print("check_all_json: FAIL: " + msg)
    sys.exit(1)


def finite(x, what):
    if not isinstance(x, (int, float)) or isinstance(x, bool) or not math.isfinite(x):
        fail(f"{what} is not a finite number: {x!r}")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    exe, path = sys.argv[1], sys.argv[2]
    proc = subprocess.run([exe, "all", "--quick", "--json", path])
    if proc.returncode != 0:
        fail(f"vf2bench all --quick exited with {proc.returncode}")
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    if doc.get("schema") != "vf2bench-all/1":
        fail(f"schema is {doc.get('schema')!r}")
    if doc.get("quick") is not True:
        fail("quick is not true")
    for key in ("machine", "started_utc", "wall_s", "all_targets_met", "benchmarks", "targets"):
        if key not in doc:
            fail(f"top-level key {key!r} missing")
    benches = doc["benchmarks"]
    for name in SECTIONS:
        if name not in benches:
            fail(f"section {name!r} missing")
        b = benches[name]
        if "error" in b:
            fail(f"{name}: {b['error']}")
        if not b.get("results"):
            fail(f"{name}: empty results")
        if not b.get("quick_reduces"):
            fail(f"{name}: quick_reduces does not say what --quick reduced")
        finite(b.get("wall_s"), f"{name}.wall_s")
        for t in b.get("targets", []):
            for key in ("name", "value", "limit", "unit", "comparison", "met", "ratio_to_limit"):
                if key not in t:
                    fail(f"{name}: target without {key!r}: {t}")
            finite(t["value"], f"{name} target {t['name']!r} value")
            if t["comparison"] not in ("<=", ">="):
                fail(f"{name}: target comparison {t['comparison']!r}")
    n_section_targets = sum(len(benches[n].get("targets", [])) for n in benches)
    if len(doc["targets"]) != n_section_targets:
        fail(f"top-level targets ({len(doc['targets'])}) != the sections' ({n_section_targets})")

    # The numbers each benchmark must have produced.
    kin = benches["kin"]["results"]["google_benchmark"]
    if len(kin) < 2:
        fail("kin: fewer than 2 Google Benchmark results")
    for r in kin:
        finite(r["cpu_ns_median"], f"kin {r['name']} cpu_ns_median")
    step = benches["step"]["results"]["rows"]
    methods = {r["method"] for r in step}
    if methods != {"brute_force", "thesis_voxel", "nanoflann_kdtree", "ours"}:
        fail(f"step: methods {sorted(methods)}")
    for r in step:
        for key in ("p50_us", "p99_us", "p999_us"):
            finite(r[key], f"step {r['method']} {key}")
    sres = benches["step"]["results"]
    floor = sres["floor"]
    if len(floor) != 1 or floor[0]["points"] != 0:
        fail(f"step: the floor row (empty map) is missing: {floor}")
    finite(floor[0]["p50_us"], "step floor p50_us")
    for r in step + floor:  # the tails told apart: wall and CPU beside the row's clock, the tail's causes counted
        t = r.get("tail")
        if t is None:
            fail(f"step: row {r['method']} {r['points']} has no tail witness")
            continue
        for key in ("wall_p999_us", "cpu_p999_us", "quiet_p999_us", "tail_cpu_over_wall"):
            finite(t[key], f"step {r['method']} tail {key}")
        if not (0 <= t["tail_machine"] <= t["tail_ticks"] and 0 <= t["tail_more_work"] <= t["tail_ticks"] and
                t["tail_ticks"] >= 1 and t["switched_ticks"] <= r["ticks"] and t["lost_ticks"] <= r["ticks"]):
            fail(f"step: row {r['method']} {r['points']}: inconsistent tail counts {t}")
        if t.get("retime_mismatches") != 0:
            fail(f"step: row {r['method']} {r['points']}: the re-run tick gave other bits: {t}")
    kinds = {(q["kind"], q["method"]) for q in sres["queries"]}
    want = {(k, m) for k in ("replay", "random") for m in ("ours", "nanoflann_kdtree", "brute_force")}
    if kinds != want:
        fail(f"step: query rows {sorted(kinds)}")
    for q in sres["queries"]:
        finite(q["p50_us"], f"step {q['kind']} {q['method']} p50_us")
        if q["method"] != "ours" and q.get("mismatches_vs_ours") != 0:
            fail(f"step: {q['kind']} {q['method']} answers differ from ours: {q.get('mismatches_vs_ours')}")
    for b in sres["bounds"]:
        if b["random_tick_max_visited"] > b["tick_bound"] or b["replay_tick_max_visited"] > b["tick_bound"]:
            fail(f"step: points visited beyond the visit bound: {b}")
        if b["search_tick_sum_visited"] > b["tick_bound"]:
            fail(f"step: the worst-case search found a tick beyond the visit bound: {b}")
        for c in b["capsules"]:
            if max(c["search_max_visited"], c["random_max_visited"], c["replay_max_visited"]) > c["bound"] + 1:
                fail(f"step: capsule {c['capsule']} visited beyond its bound: {c}")
            if c["bound"] > c["window_bound_whole_grid"]:
                fail(f"step: capsule {c['capsule']} bound above the whole grid's window bound: {c}")
    if not benches["step"]["targets"]:
        fail("step: no targets evaluated at 92,841 points")
    loop = benches["loop"]["results"]
    if not loop["ours"].get("measured"):
        fail(f"loop: our loop was not measured: {loop['ours']}")
    finite(loop["ours"]["p999_us"], "loop ours p999_us")
    link = benches["link"]["results"]
    for kind in ("lockstep", "realtime"):
        cases = {(r["mode"], r["baud"]) for r in link[kind]}
        want = {(m, b) for m in ("open_loop", "closed_loop") for b in (115200, 38400)}
        if cases != want:
            fail(f"link {kind}: cases {sorted(cases)}")
        for r in link[kind]:
            if "error" in r:
                fail(f"link {kind} {r['mode']} {r['baud']}: {r['error']}")
            if r["cycle"]["n"] < 10:
                fail(f"link {kind} {r['mode']} {r['baud']}: only {r['cycle']['n']} cycles")
            for key in ("mean_ms", "p50_ms", "p99_ms"):
                finite(r["cycle"][key], f"link {kind} {r['mode']} {r['baud']} {key}")
            finite(r["limit_ms"], "link limit_ms")
            finite(r["ratio_mean_to_limit"], "link ratio_mean_to_limit")
    cpu = {r["name"] for r in link["cpu"]}
    for want in ("BM_Link_EncodeJoint", "BM_Link_EncodeJointQuery", "BM_Link_DecodeState",
                 "BM_Link_HostClosedLoopCycle"):
        if want not in cpu:
            fail(f"link cpu: {want} missing")
    for r in link["cpu"]:
        if "error" in r:
            fail(f"link cpu {r['name']}: {r['error']}")
    rows = benches["mapload"]["results"]["rows"]
    formats = {r["format"] for r in rows}
    if formats != {"pcd_binary", "xyz_text", "vf2map"}:
        fail(f"mapload: formats {sorted(formats)}")
    for r in rows:
        for key in ("import_s_median", "build_s_median", "total_s_median"):
            finite(r[key], f"mapload {r['format']} {r['points']} {key}")
        if r["points_in_grid"] != r["points"]:
            fail(f"mapload {r['format']} {r['points']}: {r['points_in_grid']} points in the grid")
    print(f"check_all_json: OK ({len(doc['targets'])} targets, "
          f"{sum(1 for t in doc['targets'] if t['met'])} met; {doc['wall_s']:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
