#!/usr/bin/env python3
"""Negative controls of render_step_results.py --check (the CTest vf2bench_step_results_in_readme): it
passes on a freshly rendered README, and fails (exit 1, naming why) when one figure of the README differs
from the results file, when an answer mismatched, when a timed tick allocated, and when the work observed
exceeds the bound.

    check_render_step_results.py RENDER_SCRIPT RESULTS.json
"""
import copy
import json
import os
import subprocess
import sys
import tempfile


def run(script, results, readme):
    p = subprocess.run([sys.executable, script, "--check", results, readme], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main(script, results_path):
    with open(results_path, encoding="utf-8") as f:
        doc = json.load(f)
    failures = []
    with tempfile.TemporaryDirectory() as d:
        readme = os.path.join(d, "README.md")
        res = os.path.join(d, "step.json")

        def write(document):
            with open(res, "w", encoding="utf-8") as f:
                json.dump(document, f)
            with open(readme, "w", encoding="utf-8") as f:
                f.write("x\n<!-- vf2bench step results: begin -->\n<!-- vf2bench step results: end -->\ny\n")
            subprocess.run([sys.executable, script, res, readme], check=True)

        write(doc)
        rc, out = run(script, res, readme)
        if rc != 0:
            failures.append(f"fresh rendering does not pass: {out}")
        # One figure typed differently in the README.
        with open(readme, encoding="utf-8") as f:
            text = f.read()
        row = f"| {doc['results']['bounds'][0]['tick_bound']:,} |"
        if row not in text:
            failures.append(f"the bound {row} is not in the rendered block")
        with open(readme, "w", encoding="utf-8") as f:
            f.write(text.replace(row, "| 1 |", 1))
        rc, out = run(script, res, readme)
        if rc != 1 or "differs" not in out:
            failures.append(f"a changed figure passed: rc {rc}: {out}")
        # Inconsistent results files (rendered, so only the consistency check can fail them).
        for what, change, word in (
                ("a mismatch", lambda x: x["results"]["queries"][1].__setitem__("mismatches_vs_ours", 1), "mismatches"),
                ("an allocation", lambda x: x["results"]["rows"][0].__setitem__("allocs", 3), "allocations"),
                ("work above the bound", lambda x: x["results"]["bounds"][0].__setitem__(
                    "random_tick_max_visited", x["results"]["bounds"][0]["tick_bound"] + 1), "bound")):
            bad = copy.deepcopy(doc)
            change(bad)
            write(bad)
            rc, out = run(script, res, readme)
            if rc != 1 or word not in out:
                failures.append(f"{what} passed: rc {rc}: {out}")
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("ok: the check passes on a fresh rendering and fails on each of four doctored inputs")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
