#!/usr/bin/env python3
"""The README's "Measured" section, written from the committed results files (issue 16).

Every figure in that section comes from a file that a command wrote (vf2d's summary.json, vf2hil's reports,
vf2bench's JSON), committed under a `results/` folder with the commit it came from. This script renders the
section's blocks from those files; the README holds each block between

    <!-- results:NAME -->   …   <!-- /results:NAME -->

  readme_figures.py --check [README]   exit 1 and a diff when a block differs from its results (the CTest)
  readme_figures.py --write [README]   rewrite the blocks in place (after refreshing a results file)
  readme_figures.py --list             the blocks and the files each reads

The section (from "## Measured" to the next "## ") holds blocks and blank lines only, so no number in it can be
typed by hand. How to refresh a results file: the `command` of its provenance (tools/scripts/refresh-results.sh
does it for the deterministic ones).
"""
import difflib
import json
import math
import os
import re
import sys
from pathlib import Path

ROOT = Path(os.environ.get("VF2_RESULTS_ROOT") or Path(__file__).resolve().parents[2])
SECTION = "## Measured, beside the thesis"
BLOCK_RE = re.compile(r"<!-- results:([a-z0-9-]+) -->\n(.*?)<!-- /results:\1 -->\n", re.S)


class Results:
    """Reads results files relative to the repository, remembering which ones a block used."""

    def __init__(self):
        self.used = []

    def json(self, rel):
        path = ROOT / rel
        if not path.is_file():
            raise SystemExit(f"readme_figures: {rel}: missing (the results file this block is written from)")
        self.used.append(rel)
        try:
            return json.loads(path.read_text())
        except json.JSONDecodeError as e:
            raise SystemExit(f"readme_figures: {rel}: not JSON ({e})")

    def provenance(self, folder):
        p = self.json(f"{folder}/provenance.json")
        for key in ("commit", "date", "command"):
            if not p.get(key):
                raise SystemExit(f"readme_figures: {folder}/provenance.json: no '{key}'")
        return p


def need(d, key, where):
    if key not in d:
        raise SystemExit(f"readme_figures: {where}: no key '{key}'")
    return d[key]


def num(x, digits=1, unit=""):
    """A measured number; None/NaN (nothing measured) is written as such, never as 0."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a (not measured)"
    text = f"{x:,.{digits}f}"
    return f"{text} {unit}".rstrip() if unit else text


def whole(x):
    return f"{int(x):,}"


def mm(x_m, digits=1):
    return num(None if x_m is None else x_m * 1000.0, digits, "mm")


def source_line(rel, prov):
    return f"(results: `{rel}`, commit `{prov['commit'][:10]}`, {prov['date']}; `{prov['command']}`)"


# ---------------------------------------------------------------------------------------------- the blocks
BLOCKS = {}


def block(name):
    def register(fn):
        BLOCKS[name] = fn
        return fn
    return register


@block("intro")
def intro(r):
    return ("Every figure below is written by `tools/scripts/readme_figures.py` from a results file that a command "
            "wrote (each folder's `provenance.json` names the commit, the date and the command); a CTest fails when "
            "the README and the files disagree, and another re-runs the main job and fails when its committed "
            "summary is no longer what the code does. Lockstep runs are deterministic; timings are from this "
            "project's shared 2-core development VM (other builds running) and are not. Method and details: the "
            "folder READMEs named.\n")


@block("main-job")
def main_job(r):
    folder = "tools/vf2hil/results/main-job"
    prov = r.provenance(folder)
    s = r.json(f"{folder}/summary.json")
    w = f"{folder}/summary.json"
    cl = need(s, "clearance", w)
    wire = need(s, "estop_wire_ms", w)
    status = need(s, "estop_wire_status", w)

    def wire_ms(k):
        return num(wire.get(k), 3, "ms") if status.get(k) == "measured" else f"not measured ({status.get(k)})"

    self_min = need(cl, "self", w)["min_m"]
    plat_min = need(cl, "platform", w)["min_m"]
    lines = [
        f"**Main job** (`vf2d --board sim --scenario ibeam-blast`, full run) {source_line(w, prov)}:",
        f"{whole(need(s, 'ticks', w))} control ticks of 1 ms, i.e. {num(need(s, 'simulated_s', w), 1, 's')} simulated, "
        f"in {num(need(s, 'wall_s', w), 1, 's')} of wall time (lockstep: the simulation runs as fast as the host), "
        f"{whole(need(s, 'overruns', w))} overruns, {whole(need(s, 'intrusions', w))} ticks with an obstacle inside D_min; "
        f"minimum clearance to the bridge {mm(need(s, 'min_clearance_m', w))} "
        f"(self {mm(self_min)}, platform {mm(plat_min)}; intrusion ticks self {whole(cl['self']['intrusion_ticks'])}, "
        f"platform {whole(cl['platform']['intrusion_ticks'])}), haptic force "
        f"{num(need(s, 'haptic_force_min_n', w), 2)}–{num(need(s, 'haptic_force_max_n', w), 2, 'N')}, PathFollow raster "
        f"{num(need(s, 'path_completed_m', w), 2, 'm')} of {num(need(s, 'path_length_m', w), 2, 'm')} completed, "
        f"{whole(need(s, 'telemetry_dropped', w))} telemetry records lost, telemetry hash `{need(s, 'telemetry_hash', w)}` "
        "(the same on every run: a CTest re-runs the job and compares).",
        "E-stop on the wires, from the press frame on the CAN bus (mock clock): blast valve off (RPDO) "
        f"{wire_ms('blast_valve_off')}, zero force (Falcon packet) {wire_ms('zero_force')}, drive enable off (RPDO) "
        f"{wire_ms('drive_enable_off')} and `$H` on the serial line {wire_ms('robot_hold')} — drive power and the hold "
        "come after the category-1 deceleration, as designed; the controller-internal figure (gates off "
        f"{whole(need(s, 'estop_reaction_ticks', w))} ticks after its own input) is kept and named as such.",
    ]
    return "\n".join(lines) + "\n"


def figures(s, where):
    """A scenario's own figures (ScenarioSummary::figures): flat keys in summary.json after the common ones."""
    def get(key, digits=1, unit=""):
        return num(need(s, key, where), digits, unit)
    return get


def scenario(r, name):
    folder = f"tools/vf2hil/results/{name}"
    prov = r.provenance(folder)
    w = f"{folder}/summary.json"
    s = r.json(w)
    if not s.get("passed"):
        raise SystemExit(f"readme_figures: {w}: the run did not pass ({'; '.join(s.get('failures', []))}); "
                         "a README figure comes from a passing run")
    return s, w, prov


LINK_RUNS = [("open", 25, 115200), ("open", 50, 115200), ("closed", 25, 115200), ("closed", 50, 115200),
             ("open", 25, 38400), ("open", 50, 38400), ("closed", 25, 38400), ("closed", 50, 38400)]
# Thesis Table 4.1 (t_op / t_cl, its 8.8 ms of computation included) and §4.5.3's delays: quoted, not measured.
THESIS_CYCLE = {("open", 25): "17 ms", ("open", 50): "18 ms", ("closed", 25): "24 ms", ("closed", 50): "23 ms"}
THESIS_DELAY = {("open", 25): "grows with the buffer", ("open", 50): "≈ 0.95 s", ("closed", 25): "167 ms",
                ("closed", 50): "16 ms"}


@block("viewer")
def viewer(r):
    """The operator view's figures: tools/viewer/results_table.py renders them (one renderer, also for the viewer's
    own README) from what `vf2bench viewer` and viewer_instructions.sh wrote to tools/vf2bench/results/."""
    import importlib.util
    rel = "tools/viewer/results_table.py"
    spec = importlib.util.spec_from_file_location("vf2_viewer_results_table", ROOT / rel)
    if spec is None or not (ROOT / rel).is_file():
        raise SystemExit(f"readme_figures: {rel}: missing (the viewer's figures are rendered by it)")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    results = ROOT / "tools/vf2bench/results"
    for name in sorted(results.glob("viewer-*.json")):
        r.used.append(str(name.relative_to(ROOT)))
    lines = mod.block(str(results)).splitlines()
    body = [ln for ln in lines if ln not in (mod.BEGIN, mod.END)]
    while body and not body[0].strip():
        body.pop(0)
    while body and not body[-1].strip():
        body.pop()
    return ("**The operator view and the tick** (`vf2bench viewer`: the sim board's whole tick on a SCHED_FIFO "
            "RealtimeRunner at 1 kHz with the viewer server beside it; tools/viewer/README.md has the method):\n\n"
            + "\n".join(body) + "\n")


@block("robot-link")
def robot_link(r):
    s, w, prov = scenario(r, "table-4-1")
    f = figures(s, w)
    out = [f"**Robot link** (`vf2hil run table-4-1`: DensoLink ↔ MockDenso, 2.7 ms response; tools/vf2hil/README.md) "
           f"{source_line(w, prov)}. Our cycle is the link alone; the thesis's also includes its 8.8 ms of computation.",
           "",
           "| mode, speed | baud | our mean cycle | wire + response limit | time delay at points 2 → 6 (robot buffer) | thesis: cycle, delay |",
           "|---|---|---|---|---|---|"]
    for mode, pct, baud in LINK_RUNS:
        k = f"{mode}-{pct}pct-{baud}"
        delays = " → ".join(f(f"{k}.delay_p{p}_s", 2) for p in (2, 6))
        buf = f"{whole(need(s, k + '.buffer_p2', w))} → {whole(need(s, k + '.buffer_p6', w))}"
        thesis = f"{THESIS_CYCLE[(mode, pct)]}, {THESIS_DELAY[(mode, pct)]}" if baud == 115200 else "—"
        out.append(f"| {mode} loop, {pct} % | {baud:,} | {f(k + '.cycle_mean_ms', 2, 'ms')} | "
                   f"{f(k + '.cycle_limit_ms', 2, 'ms')} | {delays} s ({buf}) | {thesis} |")
    return "\n".join(out) + "\n"


@block("field-test")
def field_test(r):
    s, w, prov = scenario(r, "field-channel")
    fmax = need(s, "haptic_force_max_n", w)
    return (f"**Field test** (§4.5.4, teleop raster in the channel section) {source_line(w, prov)}: haptic force "
            f"{num(need(s, 'haptic_force_min_n', w), 2)}–{num(fmax, 2, 'N')} = "
            f"{num(need(s, 'haptic_force_min_n', w) / 9.80665, 2)}–{num(fmax / 9.80665, 2, 'kgf')} (thesis 0.2–0.8 kgf), "
            f"mean end-effector speed {num(need(s, 'mean_ee_speed_mps', w), 3, 'm/s')} (thesis ≈ 0.27 m/s), minimum "
            f"clearance {mm(need(s, 'min_clearance_m', w))}, {whole(need(s, 'intrusions', w))} intrusion ticks, "
            f"{whole(need(s, 'overruns', w))} overruns.\n")


def speed_run(v_mm_s):
    return f"v{v_mm_s}mm_s"  # hil's speed_run_name()


@block("case-studies")
def case_studies(r):
    hole, wh, ph = scenario(r, "fig-3-24-hole")
    speed, ws, ps = scenario(r, "fig-3-27-speed")
    orient, wo, po = scenario(r, "fig-3-28-orientation")
    wall, ww, pw = scenario(r, "fig-4-15-kf")
    mapping, wm, pm = scenario(r, "fig-4-12-mapping")
    fh, fs, fo, fw, fm = (figures(hole, wh), figures(speed, ws), figures(orient, wo), figures(wall, ww),
                          figures(mapping, wm))
    rows = [
        ("Fig. 3.24 hole: spot error at targets 1–4", wh, ph,
         " / ".join(fh(f"target_{k}.spot_error_mm") for k in range(1, 5)) + f" mm, minimum clearance "
         f"{mm(need(hole, 'min_clearance_m', wh))}", "reached, no collision"),
        ("Fig. 3.27 speed error at 15 / 35 / 75 mm/s", ws, ps,
         " / ".join(fs(f"{speed_run(v)}.mean_speed_error_mm_s", 2) for v in (15, 35, 75)) + " mm/s",
         "smaller when slow"),
        ("Fig. 3.28 orientation error at 15 / 35 / 75 / 115 mm/s", wo, po,
         " / ".join(fo(f"{speed_run(v)}.mean_angle_error_deg", 2) for v in (15, 35, 75, 115)) + "°",
         "grows with speed"),
        ("Fig. 4.15 wall: K_f of (4.36) / a violating K_f / (4.36) with `er_mode = approach_speed` (ours)", ww, pw,
         f"K_f {fw('kf_4_36.k_f_n', 1)} / {fw('kf_low.k_f_n', 1)} / {fw('kf_4_36_approach.k_f_n', 1, 'N')}: minimum "
         f"clearance {fw('kf_4_36.min_clearance_mm')} / {fw('kf_low.min_clearance_mm')} / "
         f"{fw('kf_4_36_approach.min_clearance_mm', 1, 'mm')}; joints over the last 500 ms up to "
         f"{fw('kf_4_36.settled_max_joint_speed_deg_s', 0)} / {fw('kf_low.settled_max_joint_speed_deg_s', 0)} / "
         f"{fw('kf_4_36_approach.settled_max_joint_speed_deg_s', 0, '°/s')} (the thesis's (3.54) swings in the field, "
         "approach_speed settles)", "holds / breaks through"),
        ("Fig. 4.12 mapping: k_sc while tracing a rectangle", wm, pm,
         f"{fm('k_sc_initial', 2)} → {fm('k_sc_max', 2)} → {fm('k_sc_end', 3)} (smallest {fm('k_sc_min', 3)}), largest "
         f"cursor step {fm('max_cursor_step_mm', 1, 'mm')} (bound {fm('max_cursor_step_bound_mm', 1, 'mm')}), origin "
         f"drift {fm('max_origin_drift_mm', 0, 'mm')}; while the hand is slow k_sc contracts at "
         f"{fm('k_sc_contraction_rate_per_s', 3, '/s')} over {fm('k_sc_contraction_ticks', 0)} ticks (the configured k_sn, "
         "(4.27))", "enlarges, drifts, returns to its size"),
    ]
    out = ["**VF² case studies through the drivers and mocks** (whole sim board, lockstep; tools/vf2hil/README.md; the "
           "lockstep core tests of `tests/core/test_field_scenarios.cpp` check the same figures without the drivers):",
           "", "| figure | ours | thesis | results |", "|---|---|---|---|"]
    for label, where, prov, ours, thesis in rows:
        out.append(f"| {label} | {ours} | {thesis} | `{where}` (`{prov['command']}`, `{prov['commit'][:10]}`, "
                   f"{prov['date']}) |")
    return "\n".join(out) + "\n"


@block("hfsc")
def hfsc(r):
    s, w, prov = scenario(r, "table-5-8-hfsc")
    f = figures(s, w)
    out = [f"**HFSC** (Tables 5.7/5.8: the simulated operator on the mock Falcon through the real driver and HapticLoop) "
           f"{source_line(w, prov)}. σ in mm, without → with HFSC, the thesis's in brackets:", "",
           "| level | φ = 20 mm | 40 mm | 60 mm | 80 mm |", "|---|---|---|---|---|"]
    cells = [(b, phi) for b in (1, 2, 3) for phi in (20, 40, 60, 80)]
    for b in (1, 2, 3):
        row = []
        for phi in (20, 40, 60, 80):
            k = f"_beta{b}_phi{phi}"
            row.append(f"{f('sigma_off_mm' + k, 2)} → {f('sigma_on_mm' + k, 2)} "
                       f"({f('thesis_sigma_off_mm' + k, 1)} → {f('thesis_sigma_on_mm' + k, 1)})")
        out.append(f"| β{b} | " + " | ".join(row) + " |")
    ratios = [need(s, f"sigma_ratio_beta{b}_phi{phi}", w) for b, phi in cells]
    ips = [need(s, f"ip_{h}_beta{b}_phi{phi}", w) for b, phi in cells for h in ("off", "on")]
    # The negative control: an operator whose scatter does not fall with speed (its own results file).
    ctrl_rel = "tools/vf2hil/results/table-5-8-hfsc/flat-scatter-quick.json"
    ctrl = r.json(ctrl_rel)
    cs = need(ctrl, "summary", ctrl_rel)
    c_ratios = {phi: [need(cs, f"sigma_ratio_beta{b}_phi{phi}", ctrl_rel) for b in (1, 2, 3)] for phi in (20, 40, 60, 80)}
    out += ["",
            f"HFSC lowers σ by at least 10 % in {whole(need(s, 'cells_improved_of_12', w))} of 12 cells, β1–β3 (the pass "
            f"criterion: all 12; σ with / without from {num(min(ratios), 3)} to {num(max(ratios), 3)}). **Read it with "
            "what the simulated operator builds in**: its scatter grows with its speed by construction (the steering "
            "law (5.22) solved for σ, plus (5.19)), any force against its motion slows it, and the robot is a "
            "first-order stand-in — so the improvement largely follows from the model. The negative control, an "
            "operator whose scatter does not fall with speed "
            f"(`{need(ctrl, 'command', ctrl_rel)}`, `{need(ctrl, 'commit', ctrl_rel)[:10]}`, `{ctrl_rel}`), improves "
            f"{whole(need(cs, 'cells_improved_of_12', ctrl_rel))} of 12 cells by 10 % (σ ratio at φ = 20 mm "
            f"{num(min(c_ratios[20]), 2)}–{num(max(c_ratios[20]), 2)}, at 40–80 mm "
            f"{num(min(c_ratios[40] + c_ratios[60] + c_ratios[80]), 2)}–{num(max(c_ratios[40] + c_ratios[60] + c_ratios[80]), 2)}) "
            f"and its run {'fails, as it must' if not cs.get('passed') else 'PASSES: the criterion cannot tell'}. "
            f"IP (5.4) is {num(min(ips), 0)}–{num(max(ips), 0)} against the thesis's 6–25 (a faster operator; "
            "tools/vf2hil/README.md)."]
    return "\n".join(out) + "\n"


class Text:
    """A text report a command wrote (vf2hil faults / adversarial / soak, the fuzz summary): figures by pattern."""

    def __init__(self, r, rel):
        path = ROOT / rel
        if not path.is_file():
            raise SystemExit(f"readme_figures: {rel}: missing (the results file this block is written from)")
        r.used.append(rel)
        self.rel, self.text = rel, path.read_text()

    def find(self, pattern, group=1):
        m = re.search(pattern, self.text, re.M)
        if not m:
            raise SystemExit(f"readme_figures: {self.rel}: no line matches /{pattern}/ (has the report's format changed?)")
        return m.group(group)

    def all(self, pattern):
        return re.findall(pattern, self.text, re.M)


def to_int(text):
    return int(text.replace(",", ""))


def fault_campaign_row(r, folder):
    """One row of the reliability table from a fault campaign's reports (several processes: summed)."""
    prov = r.provenance(folder)
    reports = [Text(r, f"{folder}/{name}") for name in need(prov, "files", f"{folder}/provenance.json")]
    runs = sum(to_int(t.find(r"^vf2hil faults: (\d+) runs")) for t in reports)
    injected = sum(to_int(t.find(r"^total injected: (\d+)")) for t in reports)
    violations = sum(to_int(t.find(r"^violations: (\d+)")) for t in reports)
    must = gated = 0
    for t in reports:
        # A kind with no gated fault prints one "n/a" for its three reaction figures (cmd_faults.cpp).
        rows = t.all(r"^[a-z-]+\s+(\d+)\s+(\d+)\s+(\d+)\s+\d+\s+\d+(?:(?:\s+\d+){3}|\s+n/a)$")
        # The per-kind rows must add up to the report's own total, or a row was not read.
        if sum(int(row[0]) for row in rows) != to_int(t.find(r"^total injected: (\d+)")):
            raise SystemExit(f"readme_figures: {t.rel}: the per-kind rows do not add up to 'total injected'")
        for row in rows:
            must += int(row[1])
            gated += int(row[2])
    seeds = sorted({int(x) for t in reports for x in t.all(r"^VIOLATION seed (\d+):")})
    clear_min = min(float(t.find(r"^minimum clearance per run \(m\): min ([0-9.e-]+)")) for t in reports)
    restricted = ""
    if "restricted" in folder:
        # Invariant 5: the closest jet with the valve open on its wire, over every run.
        closest = min(float(t.find(r"closest stream with the valve open on its wire ([0-9.]+) mm")) for t in reports)
        restricted = f"; restricted panel (invariant 5): closest jet with the valve open on its wire {num(closest, 1, 'mm')}"
    return (f"| fault injection (`{prov['command']}`) | `{folder}/` (`{prov['commit'][:10]}`, {prov['date']}) | "
            f"{runs:,} runs, {injected:,} faults injected, {must:,} of them must gate, {gated:,} gated (per-kind "
            f"reaction times and bounds in the reports), **violations: {violations}**" + (f" (seeds {', '.join(map(str, seeds))})" if seeds else "")
            + f"; smallest minimum clearance of a run {num(clear_min * 1e3, 1, 'mm')}{restricted} |")


@block("reliability")
def reliability(r):
    out = ["**Reliability** (tools/vf2hil/RELIABILITY.md says how each campaign works and what each finding was):", "",
           "| campaign | results | figures |", "|---|---|---|"]
    # The fault campaigns, possibly in several processes (one report each): summed.
    out.append(fault_campaign_row(r, "tools/vf2hil/results/faults-1000"))
    out.append(fault_campaign_row(r, "tools/vf2hil/results/faults-restricted-1000"))
    # Adversarial operators.
    folder = "tools/vf2hil/results/adversarial-1000"
    prov = r.provenance(folder)
    t = Text(r, f"{folder}/adversarial-report.txt")
    row = t.find(r"^\| all \| (.*)$").split(" | ")
    out.append(f"| adversarial operators (`{prov['command']}`) | `{folder}/` (`{prov['commit'][:10]}`, {prov['date']}) | "
               f"{to_int(row[0]):,} runs of 10 attacker kinds: {row[1]} intrusion ticks, {row[2]} other violations; "
               f"minimum clearance per run: min {row[4]} mm, p1 {row[5]}, p5 {row[6]}, p50 {row[7]} mm; Teleop "
               f"{row[9]} % of the time |")
    # Soak (real time: depends on the machine and its load).
    folder = "tools/vf2hil/results"
    prov = r.provenance(f"{folder}/soak")
    t = Text(r, f"{folder}/soak/{need(prov, 'files', folder + '/soak/provenance.json')[0]}")
    soak = {
        "seconds": t.find(r"^vf2hil soak: ([0-9.]+) s"),
        "overruns": t.find(r"overruns (\d+) \("),
        "overrun_pct": t.find(r"overruns \d+ \(([0-9.]+) %"),
        "windows": t.find(r"windows over the budget (\d+ of \d+)"),
        "rss": t.find(r"growth after init (\d+) KiB"),
        "wake_max": t.find(r"wake latency.*max (\d+)"),
        "intrusions": t.find(r"intrusions (\d+)"),
        "dropped": t.find(r"written, (\d+) dropped"),
        "verdict": t.find(r"^soak: (\w+)"),
    }
    out.append(f"| soak, real time (`{prov['command']}`) | `{t.rel}` (`{prov['commit'][:10]}`, {prov['date']}) | "
               f"{soak['seconds']} s; overruns {soak['overruns']} ({soak['overrun_pct']} %), one-second windows over "
               f"the overrun budget {soak['windows']}; RSS growth after init {soak['rss']} KiB; wake-up latency max "
               f"{soak['wake_max']} µs; intrusions {soak['intrusions']}, telemetry records dropped {soak['dropped']}; "
               f"verdict: {soak['verdict']} (the budget needs the bridge PC: RELIABILITY.md) |")
    # Fuzzing.
    prov = r.provenance(f"{folder}/fuzz")
    t = Text(r, f"{folder}/fuzz/{need(prov, 'files', folder + '/fuzz/provenance.json')[0]}")
    rows = t.all(r"^(\w+)\s+(\d+)\s+\d+\s+\d+\s+\d+\s+\d+ (\w+)$")
    execs = [int(x[1]) for x in rows]
    findings = [x[0] for x in rows if x[2] != "ok"]
    out.append(f"| fuzzing, libFuzzer + ASan/UBSan (`{prov['command']}`) | `{t.rel}` (`{prov['commit'][:10]}`, "
               f"{prov['date']}) | {len(rows)} targets, {min(execs):,}–{max(execs):,} executions each, "
               + (f"findings in {', '.join(findings)}" if findings else "no finding") + " |")
    return "\n".join(out) + "\n"


def target_row(section, t, where):
    for key in ("name", "value", "limit", "unit", "comparison", "met"):
        need(t, key, where)
    unit = {"us": "µs", "x": "×"}.get(t["unit"], t["unit"])
    value, limit = t["value"], t["limit"]
    if value is None:
        verdict = "not measured"
    elif t["met"]:
        verdict = "met"
    else:
        factor = value / limit if t["comparison"] == "<=" else (limit / value if value else math.inf)
        verdict = f"**missed** ({num(factor, 2)}× off)"
    cmp = {"<=": "≤", ">=": "≥"}.get(t["comparison"], t["comparison"])
    return f"| {section} | {t['name']} | {num(value, 2)} {unit} | {cmp} {num(limit, 2)} {unit} | {verdict} |"


@block("coverage")
def coverage(r):
    s, w, prov = scenario(r, "coverage-raster")
    get = figures(s, w)
    bench_rel = "tools/vf2bench/results/coverage.json"
    b = r.json(bench_rel)
    ratio = need(need(b, "results", bench_rel), "coverage_step_to_controller_step", bench_rel)
    target = need(b, "targets", bench_rel)[0]
    limit = need(target, "limit", bench_rel)
    verdict = ("met" if need(target, "met", bench_rel) else
               f"**missed**, {num(ratio / limit, 1)}× the limit" if ratio is not None else "not measured")
    runs = {g["name"]: g for g in need(need(b, "results", bench_rel), "google_benchmark", bench_rel)}

    def ns(name):
        return num(need(runs, name, bench_rel)["cpu_ns_median"] / 1000.0, 2, "µs")
    status_targets = need(b, "targets", bench_rel)[1:3]
    status_verdict = ("not measured" if len(status_targets) != 2 else
                      "met" if all(need(t, "met", bench_rel) for t in status_targets) else "**missed**")
    return (f"**Blasting coverage** (issue 20; `vf2hil run coverage-raster`, full run) {source_line(w, prov)}: PathFollow on "
            f"a raster planned from the spot's footprint (rows {get('row_spacing_mm')} mm apart, footprint radius "
            f"{get('planned_footprint_radius_mm')} mm, {get('path_speed_mm_s')} mm/s) blasted **{get('coverage_percent')} %** of "
            f"the selected web region on the wires (pass ≥ 95 %; the control task's own figure "
            f"{get('controller_coverage_percent')} %), largest unblasted patch {get('largest_unblasted_mm2', 0)} mm², "
            f"{get('over_blast_percent')} % over-blasted (target {get('target_dwell_s_per_m2', 0)} s/m²); the report's "
            f"`coverage.png` shows the unblasted areas. Cost in the tick (`{bench_rel}`, "
            f"CPU medians side by side): coverage step {ns('BM_Coverage_Step_q7_200')} (q7 200 mm) / "
            f"{ns('BM_Coverage_Step_q7_500')} (500 mm) against the controller step {ns('BM_Coverage_ControllerStep')}: "
            f"ratio {num(ratio, 3)} (target ≤ {num(limit, 2)}: {verdict}). It is updated in the tick all the same "
            "(a few µs of the 1 ms period; a reader of the telemetry ring would lose dwell whenever the ring drops a "
            "record): core/README-field.md. The live view's per-voxel status bytes, side by side with them switched "
            f"off: with / without {num(need(b['results'], 'status_bytes_ratio_q7_200', bench_rel), 3)} (q7 200 mm), "
            f"{num(need(b['results'], 'status_bytes_ratio_q7_500', bench_rel), 3)} (500 mm) (target ≤ 1.10: "
            f"{status_verdict}).\n")


@block("benchmarks")
def benchmarks(r):
    out = []
    step_rel = "tools/vf2bench/results/step.json"
    step = r.json(step_rel)
    all_rel = "tools/vf2bench/results/bench-all.json"
    doc = r.json(all_rel)
    prov_all = r.provenance("tools/vf2bench/results")
    out.append("**Benchmarks** (`vf2bench`, side by side in one process per file; tools/vf2bench/README.md has the "
               f"method and the JSON schema): `{all_rel}` (`{prov_all['command']}`, `{prov_all['commit'][:10]}`, "
               f"{prov_all['date']}, {need(doc, 'machine', all_rel)}) and `{step_rel}` (`{need(step, 'command', step_rel)}`, "
               f"`{need(step, 'commit', step_rel)[:10]}`, {need(step, 'machine', step_rel)}).")
    out += ["", "| benchmark | target | measured | limit | verdict |", "|---|---|---|---|---|"]
    for name, b in need(doc, "benchmarks", all_rel).items():
        if "error" in b:
            out.append(f"| {name} | — | error: {b['error']} | — | not measured |")
            continue
        for t in b.get("targets", []):
            out.append(target_row(name, t, all_rel))
    for t in need(step, "targets", step_rel):
        out.append(target_row("step", t, step_rel))
    kin = need(doc, "benchmarks", all_rel).get("kin")
    if kin:
        parts = [f"{g['name']} {num(need(g, 'cpu_ns_median', all_rel), 0, 'ns')}"
                 for g in need(kin["results"], "google_benchmark", all_rel)]
        out += ["", "Kinematics (median CPU time per call, no target): " + "; ".join(parts) + "."]
    return "\n".join(out) + "\n"


def render(name, r=None):
    r = r or Results()
    return BLOCKS[name](r), r.used


def section_bounds(text):
    start = text.find(SECTION)
    if start < 0:
        raise SystemExit(f"readme_figures: README has no '{SECTION}' section")
    body = start + len(SECTION) + 1
    nxt = text.find("\n## ", body)
    return body, (len(text) if nxt < 0 else nxt + 1)


def check_section_is_generated(text):
    """The section's text outside the blocks: blank lines only."""
    lo, hi = section_bounds(text)
    rest = BLOCK_RE.sub("", text[lo:hi])
    stray = [line for line in rest.splitlines() if line.strip()]
    return stray


def main(argv):
    mode = argv[1] if len(argv) > 1 else "--check"
    readme = Path(argv[2]) if len(argv) > 2 else ROOT / "README.md"
    if mode == "--list":
        for name in BLOCKS:
            _, used = render(name)
            print(f"{name}: {', '.join(used)}")
        return 0
    if mode not in ("--check", "--write"):
        print(__doc__, file=sys.stderr)
        return 2
    text = readme.read_text()
    lo, hi = section_bounds(text)
    found = BLOCK_RE.findall(text[lo:hi])
    names = [n for n, _ in found]
    problems = []
    for n in sorted(set(BLOCKS) - set(names)):
        problems.append(f"block '{n}' is missing from the section (add '<!-- results:{n} -->…<!-- /results:{n} -->')")
    for n in names:
        if n not in BLOCKS:
            problems.append(f"block '{n}' has no renderer in {Path(__file__).name}")
    stray = check_section_is_generated(text)
    for line in stray:
        problems.append(f"text outside a results block in the section (type no figure by hand): {line[:100]!r}")

    def replace(m):
        name = m.group(1)
        if name not in BLOCKS:
            return m.group(0)
        want, used = render(name)
        if m.group(2) != want:
            if mode == "--check":
                diff = "".join(difflib.unified_diff(m.group(2).splitlines(True), want.splitlines(True),
                                                    f"README.md [{name}]", f"from {', '.join(used)}"))
                problems.append(f"block '{name}' differs from its results files:\n{diff}")
        return f"<!-- results:{name} -->\n{want}<!-- /results:{name} -->\n"

    new_section = BLOCK_RE.sub(replace, text[lo:hi])
    if mode == "--write":
        readme.write_text(text[:lo] + new_section + text[hi:])
        print(f"readme_figures: wrote {len(names)} block(s) of {readme}")
    if problems:
        for p in problems:
            print(f"readme_figures: {readme}: {p}", file=sys.stderr)
        return 1
    if mode == "--check":
        print(f"readme_figures: {len(names)} block(s) of {readme} agree with their results files")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
