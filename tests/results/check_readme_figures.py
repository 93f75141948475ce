#!/usr/bin/env python3
"""Negative controls of readme_figures.py --check: it must fail (exit 1, naming what) when
  1. a figure inside a results block of the README is changed by hand,
  2. a line is typed into the Measured section outside the blocks,
  3. a results file changes under an unchanged README,
and pass on the unchanged copy (so the failures come from the changes).

Usage: check_readme_figures.py SOURCE_DIR SCRATCH_DIR
"""
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

src, scratch = Path(sys.argv[1]), Path(sys.argv[2])
script = src / "tools/scripts/readme_figures.py"
failures = []


def check(root, readme, expect, needle, what):
    env = dict(os.environ, VF2_RESULTS_ROOT=str(root))
    p = subprocess.run(["/usr/bin/python3", str(script), "--check", str(readme)], env=env, capture_output=True, text=True)
    out = p.stdout + p.stderr
    ok = p.returncode == expect and (needle is None or needle in out)
    print(f"{'ok  ' if ok else 'FAIL'} {what}: exit {p.returncode} (want {expect})" + ("" if ok else f"\n{out}"))
    if not ok:
        failures.append(what)


if scratch.exists():
    shutil.rmtree(scratch)
# A copy of what the check reads: the README and the results folders.
for rel in ("tools/vf2hil/results", "tools/vf2bench/results", "tools/viewer/results"):
    if (src / rel).is_dir():
        shutil.copytree(src / rel, scratch / rel)
(scratch / "tools/viewer").mkdir(parents=True, exist_ok=True)
shutil.copy(src / "tools/viewer/results_table.py", scratch / "tools/viewer/results_table.py")  # the viewer block's renderer
text = (src / "README.md").read_text()
(scratch / "README.md").write_text(text)
check(scratch, scratch / "README.md", 0, None, "the unchanged copy passes")

# 1. a figure changed by hand: the first number inside the main-job block.
m = re.search(r"<!-- results:main-job -->\n(.*?)<!-- /results:main-job -->", text, re.S)
block = m.group(1)
n = re.search(r"\d+\.\d", block)
changed = block[:n.start()] + str((int(block[n.start()]) + 1) % 10) + block[n.start() + 1:]
(scratch / "README.changed.md").write_text(text.replace(block, changed))
check(scratch, scratch / "README.changed.md", 1, "block 'main-job' differs", "a figure changed by hand in the README")

# 2. a typed line in the section, outside any block.
typed = text.replace("## Measured, beside the thesis\n", "## Measured, beside the thesis\n\nThe tick takes 3 µs.\n", 1)
(scratch / "README.typed.md").write_text(typed)
check(scratch, scratch / "README.typed.md", 1, "text outside a results block", "a line typed into the section")

# 3. a results file changed under the unchanged README.
summary = scratch / "tools/vf2hil/results/main-job/summary.json"
s = json.loads(summary.read_text())
s["min_clearance_m"] = s["min_clearance_m"] + 0.01
summary.write_text(json.dumps(s))
check(scratch, scratch / "README.md", 1, "block 'main-job' differs", "a changed results file")

sys.exit(1 if failures else 0)
