#!/usr/bin/python3
"""PNG plots from a vf2hil run's telemetry.csv, in the style of the thesis's figures.

    plot_run.py RUN_DIR [RUN_DIR ...]   (reads each RUN_DIR/telemetry.csv, writes RUN_DIR/*.png)

Several run directories are plotted in one process (`vf2hil run --all` passes every scenario's): the
python start and the matplotlib import (≈ 1.5 s) are paid once.

Which plots a run gets depends on the columns its CSV has:
  * q_command_<j>[_deg] and q_<j>[_deg]  -> joints_<run>.png: virtual (dashed) vs actual (solid), Fig. 4.22/4.25/4.28
  * the same, with a `run` column        -> also delay_<run>.png: time delay of J1, Fig. 4.23/4.26
                                            (not for SimWorld CSVs with a `run` column: runs folded into one)
  * force_haptic_x/y/z                   -> haptic_force.png: |F_h| over time in N (the unit vf2hil prints;
                                            the thesis's kgf on the right axis), Fig. 4.24/4.34
  * ee_speed_mps                         -> ee_speed.png, Fig. 3.27/4.35
  * ee_speed (SimWorld telemetry)        -> ee_speed.png, every run on one axis (desired speed dashed when
                                            the run is named vNNmm_s), Fig. 3.27/4.35
  * ee_position_x/y/z                    -> ee_trajectory.png: the blasting spot (and the cursor / path
                                            target) in three views, Fig. 3.24/3.26/4.15
  * ee_direction_* and target_direction_* -> ee_orientation.png: angle between the stream and the desired
                                            direction over time, per run, Fig. 3.28 (d)
  * clearance_link_* with a `run` column -> clearance.png: smallest link-to-obstacle distance to D_min per
                                            run, Fig. 4.15
  * cursor_u_mm / cursor_v_mm (+ track)  -> cursor_scatter.png around the track, Fig. 5.34
  * haptic_force_n + ee_speed_mps (+ case) -> force_speed.png: haptic force (N) vs end-effector speed, Fig. 5.34 left
  * RUN_DIR/workspace.csv (fig-4-12-mapping: cursor/origin/ee, k_sc, cursor_speed_mps, fast)
                                         -> workspace_path.png (Fig. 4.12 style) and workspace_k_sc.png (Fig. 4.13)
  * RUN_DIR/teleop.csv (orientation-mode, stream-length, six-dof: the measured spot and nozzle, the mode)
                                         -> teleop_modes.png (Fig. 3.28 style: nozzle along the spot's path,
                                            turn and drift over time, the teleop mode shaded)
  * RUN_DIR/coverage.csv (coverage-raster: every blast voxel's centre, dwell, in_region, blasted; the target
    dwell in its `#` footer)             -> coverage.png: the web as the robot sees it (y, z), unblasted voxels
                                            red, blasted green, over-blasted purple, the
                                            selected region outlined (issue 20)
No empty or flat plot is written: a plot whose quantity never varies (no force rendered, no obstacle in
range, an arm that did not move) is left out — an older PNG of that name is removed — and the reason is
printed and written to RUN_DIR/report.md under "Plots not written".
Headless (Agg). Needs only python3 + matplotlib (Debian: python3-matplotlib). Exit 0 when every plot
that the columns allow was written; 1 when some RUN_DIR's CSV was unreadable (the other directories are
still plotted); 2 without a RUN_DIR.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

KGF = 9.80665

# Plots left out of the run directory being plotted, with the reason: (file name, why). plot_run_dir()
# resets it, reports it and writes it into report.md.
SKIPPED = []


def varies(values, tol=1e-12):
    """True when the finite values exist and are not all the same (a plot of them shows something)."""
    finite = [v for v in values if math.isfinite(v)]
    return bool(finite) and max(finite) - min(finite) > tol


def skip(out_dir, filename, why):
    """Records that out_dir/filename is not written, and why; removes an older file of that name. None."""
    SKIPPED.append((filename, why))
    try:
        os.remove(os.path.join(out_dir, filename))
    except FileNotFoundError:
        pass
    return None


def force_axes(ax):
    """The thesis's unit beside ours: a right-hand axis in kgf on a force axis in N."""
    sec = ax.secondary_yaxis("right", functions=(lambda n: n / KGF, lambda k: k * KGF))
    sec.set_ylabel("(kgf, as in the thesis)")

# Fixed margins for the single-axis time plots of SimWorld's telemetry (ee_speed, ee_orientation,
# clearance): tight_layout would lay each figure out by drawing it once more.
TIME_PLOT_MARGINS = dict(left=0.1, right=0.97, bottom=0.13, top=0.9)


def label_axes(ax, xlabel, ylabel, title, legend=None, grid=True, title_size=None):
    """The axis labels and title, the light grid every plot here has (unless grid=False), and a legend
    with the options in `legend` (a dict; None: no legend)."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title_size is None:
        ax.set_title(title)
    else:
        ax.set_title(title, fontsize=title_size)
    if grid:
        ax.grid(True, alpha=0.3)
    if legend is not None:
        ax.legend(**legend)


def save_figure(fig, out_dir, filename, margins=None):
    """Writes the figure to out_dir/filename (110 dpi) and closes it; returns the path. `margins`:
    fixed subplots_adjust margins (a dict), else tight_layout."""
    path = os.path.join(out_dir, filename)
    if margins is None:
        fig.tight_layout()
    else:
        fig.subplots_adjust(**margins)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def in_order_of_appearance(values):
    """The distinct values, in the order they first appear."""
    return list(dict.fromkeys(values))


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError("empty")
    header = rows[0]
    cols = {name: [] for name in header}
    for r in rows[1:]:
        if len(r) != len(header):
            continue
        for name, v in zip(header, r):
            cols[name].append(v)
    return header, cols


def floats(vals):
    out = []
    for v in vals:
        try:
            out.append(float(v))
        except ValueError:
            out.append(float("nan"))
    return out


def joint_columns(header):
    """(virtual, actual, unit) column names for joints 1..6, or None."""
    for suffix, unit in (("_deg", "deg"), ("", "rad")):
        virt = [f"q_command_{j}{suffix}" for j in range(1, 7)]
        act = [f"q_{j}{suffix}" for j in range(1, 7)]
        if all(c in header for c in virt + act):
            return virt, act, unit
    return None


def plot_joints(out_dir, tag, t, cols, jc):
    virt, act, unit = jc
    fig, ax = plt.subplots(figsize=(9, 5))
    for j in range(6):
        line, = ax.plot(t, floats(cols[act[j]]), "-", lw=1.2, label=f"J{j + 1} actual")
        ax.plot(t, floats(cols[virt[j]]), "--", lw=1.0, color=line.get_color(), label=f"J{j + 1} virtual")
    label_axes(ax, "time (s)", f"joint angle ({unit})", f"Joint angles, virtual (dashed) and actual (solid) — {tag}",
               legend=dict(ncol=3, fontsize=7))
    return save_figure(fig, out_dir, f"joints_{tag}.png")


def delay_series(t, virt, act, tol):
    """For each sample, how long ago the virtual J1 was where the actual J1 is now (monotone match)."""
    out_t, out_d = [], []
    k = 0
    for i in range(len(t)):
        # advance k while the virtual robot at k has not yet reached the actual value (within tol)
        while k < i and abs(virt[k] - act[i]) > tol:
            k += 1
        if abs(virt[k] - act[i]) <= tol and abs(act[i] - act[max(i - 1, 0)]) > 1e-6:
            out_t.append(t[i])
            out_d.append(t[i] - t[k])
    return out_t, out_d


def plot_delay(out_dir, tag, t, cols, jc):
    virt = floats(cols[jc[0][0]])
    act = floats(cols[jc[1][0]])
    dt, dd = delay_series(t, virt, act, 0.5 if jc[2] == "deg" else 0.01)
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(dt, dd, ".", ms=2)
    label_axes(ax, "time (s)", "delay of J1 (s)", f"Time delay, actual behind virtual — {tag}")
    return save_figure(fig, out_dir, f"delay_{tag}.png")


def split_runs(cols, n):
    """[(run name, row indices)] in order of appearance; one run "run" without a `run` column."""
    if "run" not in cols:
        return [("run", list(range(n)))]
    idx = {}
    for i, r in enumerate(cols["run"]):
        idx.setdefault(r, []).append(i)
    return list(idx.items())  # (dicts keep the order of insertion)


def thin(idx, max_points=1500):
    """Every k-th of the row indices so a line has at most about max_points points (drawing time)."""
    step = max(1, len(idx) // max_points)
    return idx[::step]


def desired_speed(run):
    """The desired speed (m/s) of a run named like v35mm_s, else None."""
    if run.startswith("v") and run.endswith("mm_s"):
        try:
            return float(run[1:-4]) * 1e-3
        except ValueError:
            return None
    return None


def plot_sim_ee_speed(out_dir, t_all, cols):
    """SimWorld's ee_speed (NaN while the controller does not step), every run on one axis, each run's
    desired speed dashed in its colour when the run is named like v35mm_s."""
    speed = floats(cols["ee_speed"])
    if not varies(speed):
        return skip(out_dir, "ee_speed.png", "the end-effector speed never varied (the arm did not move)")
    fig, ax = plt.subplots(figsize=(8, 4))
    top = 0.0
    for run, idx in split_runs(cols, len(speed)):
        idx = thin(idx)
        line, = ax.plot([t_all[i] for i in idx], [speed[i] * 1e3 for i in idx], lw=0.8, label=run)
        v = desired_speed(run)
        if v is not None:
            ax.axhline(v * 1e3, color=line.get_color(), ls="--", lw=0.8)
            top = max(top, 2.0 * v * 1e3)
    if top > 0:
        ax.set_ylim(0, top)
    label_axes(ax, "time (s)", "end-effector speed (mm/s)", "End-effector (blasting spot) speed; desired dashed",
               legend=dict(fontsize=7, loc="upper left"))
    return save_figure(fig, out_dir, "ee_speed.png", TIME_PLOT_MARGINS)


def plot_ee_trajectory(out_dir, cols):
    """The blasting spot in top (x-y), side (x-z) and front (y-z) views; the motion target (cursor or path
    target, target1_*) thin and dashed where the CSV has it."""
    p = [floats(cols[f"ee_position_{a}"]) for a in "xyz"]
    tgt = [floats(cols[f"target1_{a}"]) for a in "xyz"] if all(f"target1_{a}" in cols for a in "xyz") else None
    moving = None
    if "supervisor_state" in cols:  # Teleop (4) / PathFollow (5): where a target drives the spot
        moving = [s in ("4", "5") for s in cols["supervisor_state"]]
    runs = split_runs(cols, len(p[0]))
    views = (("x", "y", 0, 1, "top"), ("x", "z", 0, 2, "side"), ("y", "z", 1, 2, "front"))
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.8))
    for ax, (lx, ly, i, j, title) in zip(axes, views):
        for run, idx in runs:
            idx = thin(idx)
            line, = ax.plot([p[i][k] for k in idx], [p[j][k] for k in idx], lw=1.0, label=f"spot {run}")
            if tgt is not None and moving is not None:
                mi = [k for k in idx if moving[k]]
                ax.plot([tgt[i][k] for k in mi], [tgt[j][k] for k in mi], "--", lw=0.6, color=line.get_color(),
                        alpha=0.6, label=f"target {run}")
            if idx:
                ax.plot(p[i][idx[0]], p[j][idx[0]], "o", ms=4, color=line.get_color())
        ax.set_aspect("equal", adjustable="datalim")
        label_axes(ax, f"{lx} (m)", f"{ly} (m)", f"Blasting spot, {title} view", title_size=9)
    axes[0].legend(fontsize=6)
    return save_figure(fig, out_dir, "ee_trajectory.png", dict(left=0.06, right=0.98, bottom=0.12, top=0.92, wspace=0.3))


def plot_ee_orientation(out_dir, t_all, cols):
    """Angle (deg) between the stream direction and the desired one, per run, from the run's first tick
    with a desired direction (Fig. 3.28 d)."""
    e = [floats(cols[f"ee_direction_{a}"]) for a in "xyz"]
    d = [floats(cols[f"target_direction_{a}"]) for a in "xyz"]
    runs = split_runs(cols, len(e[0]))
    fig, ax = plt.subplots(figsize=(8, 4))
    plotted = False
    for run, idx in runs:
        ts, ang = [], []
        for k in thin(idx, 3000):
            n = math.sqrt(d[0][k] ** 2 + d[1][k] ** 2 + d[2][k] ** 2)
            if not n > 0:  # NaN: the target had no direction this tick
                continue
            dot = (e[0][k] * d[0][k] + e[1][k] * d[1][k] + e[2][k] * d[2][k]) / n
            ts.append(t_all[k])
            ang.append(math.degrees(math.acos(max(-1.0, min(1.0, dot)))))
        if ts:
            t0 = ts[0]
            ax.plot([x - t0 for x in ts], ang, lw=0.8, label=run)
            plotted = True
    if not plotted:
        plt.close(fig)
        return None
    label_axes(ax, "time since the first directed target (s)", "orientation error (deg)",
               "Stream direction vs desired direction", legend=dict(fontsize=7))
    return save_figure(fig, out_dir, "ee_orientation.png", TIME_PLOT_MARGINS)


def plot_clearance(out_dir, t_all, cols):
    """Smallest link-to-obstacle clearance (clearance_link_*: to D_min, negative = inside it) over time per
    run; ticks with no obstacle within any field are left out (Fig. 4.15)."""
    links = [floats(cols[c]) for c in cols if c.startswith("clearance_link_")]
    n = len(links[0])
    c = [min(l[k] for l in links) for k in range(n)]
    if not varies([v if abs(v) < 10 else float("nan") for v in c]):
        return skip(out_dir, "clearance.png", "no obstacle point was in range of any link's field (nothing measured)")
    fig, ax = plt.subplots(figsize=(8, 4))
    for run, idx in split_runs(cols, n):
        idx = thin(idx, 3000)
        ax.plot([t_all[k] for k in idx], [c[k] * 1e3 if abs(c[k]) < 10 else float("nan") for k in idx], lw=0.8,
                label=run)
    ax.axhline(0.0, color="r", lw=0.8, ls="--", label="D_min")
    label_axes(ax, "time (s)", "clearance to D_min (mm)", "Smallest link-to-obstacle clearance", legend=dict(fontsize=7))
    return save_figure(fig, out_dir, "clearance.png", TIME_PLOT_MARGINS)


def time_axis(cols):
    if "time_ns" in cols:
        return [v * 1e-9 for v in floats(cols["time_ns"])]
    if "t_s" in cols:
        return floats(cols["t_s"])
    raise ValueError("no time_ns or t_s column")


def plot_force_speed(out_dir, cols):
    """Fig. 5.34 left: the haptic force against the end-effector speed, one colour per case."""
    groups = cols.get("case", ["all"] * len(cols["ee_speed_mps"]))
    if not varies(floats(cols["haptic_force_n"])):
        return skip(out_dir, "force_speed.png", "the haptic force never varied (no force rendered)")
    fig, ax = plt.subplots(figsize=(6, 5))
    for g in in_order_of_appearance(groups)[:8]:
        idx = [i for i, x in enumerate(groups) if x == g]
        ax.plot([float(cols["ee_speed_mps"][i]) for i in idx], [float(cols["haptic_force_n"][i]) for i in idx],
                ".", ms=1.5, label=g)
    label_axes(ax, "end-effector speed (m/s)", "haptic force (N)", "Haptic force vs end-effector speed",
               legend=dict(fontsize=6, markerscale=6))
    force_axes(ax)
    return save_figure(fig, out_dir, "force_speed.png")


def plot_workspace(out_dir):
    """fig-4-12-mapping's workspace.csv: the path on the web (Fig. 4.12) and k_sc / cursor speed (Fig. 4.13)."""
    path = os.path.join(out_dir, "workspace.csv")
    if not os.path.exists(path):
        return []
    header, cols = read_csv(path)
    need = ["time_ns", "state", "k_sc", "cursor_speed_mps", "fast"] + [f"{p}_{a}_m" for p in ("cursor", "origin", "ee")
                                                                       for a in "xyz"]
    if any(c not in cols for c in need):
        return []
    idx = [i for i, st in enumerate(cols["state"]) if st == "Teleop"]
    if not idx:
        return []
    t = [float(cols["time_ns"][i]) * 1e-9 for i in idx]

    def series(name):
        return [float(cols[name][i]) for i in idx]

    written = []
    # The web is the plane x = const: horizontal y, vertical z (as the camera sees it).
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(series("cursor_y_m"), series("cursor_z_m"), "-", lw=0.6, color="tab:green", label="haptic cursor")
    ax.plot(series("ee_y_m"), series("ee_z_m"), "-", lw=1.2, color="k", label="end-effector")
    ax.plot(series("origin_y_m"), series("origin_z_m"), "--", lw=0.8, color="tab:blue", label="workspace origin 0_p_h")
    ax.set_aspect("equal", adjustable="datalim")
    label_axes(ax, "y (m)", "z (m)", "Workspace mapping: paths on the I-beam web", legend=dict(fontsize=7))
    written.append(save_figure(fig, out_dir, "workspace_path.png"))

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax1.plot(t, series("k_sc"), lw=1.0)
    ax1.set_ylabel("k_sc")
    ax1.set_title("Workspace scale and cursor speed (fast branch shaded)")
    ax1.grid(True, alpha=0.3)
    ax2.plot(t, series("cursor_speed_mps"), lw=0.8)
    ax2.set_ylabel("cursor speed (m/s)")
    ax2.set_xlabel("time (s)")
    ax2.grid(True, alpha=0.3)
    fast = series("fast")
    for ax in (ax1, ax2):
        start = None
        for k, f in enumerate(fast + [0.0]):
            if f > 0.5 and start is None:
                start = k
            elif f <= 0.5 and start is not None:
                ax.axvspan(t[start], t[min(k, len(t) - 1)], color="tab:orange", alpha=0.2, lw=0)
                start = None
    written.append(save_figure(fig, out_dir, "workspace_k_sc.png"))
    return written


def plot_coverage(out_dir):
    """coverage-raster's coverage.csv: the blast surface seen from the robot, the unblasted areas in red."""
    path = os.path.join(out_dir, "coverage.csv")
    if not os.path.exists(path):
        return []
    target, over = None, None
    with open(path, encoding="utf-8") as f:
        footer = [line for line in f if line.startswith("#")]
    words = (footer[-1] if footer else "").replace(";", " ").split()
    box = None
    for i, w in enumerate(words):
        if w == "target" and i + 1 < len(words):
            target = float(words[i + 1])
        if w == "above" and i + 1 < len(words):
            over = float(words[i + 1])
        if w == "region" and i + 6 < len(words):
            box = (float(words[i + 2]), float(words[i + 3]), float(words[i + 5]), float(words[i + 6]))
    header, cols = read_csv(path)
    need = ["x", "y", "z", "dwell_s_per_m2", "in_region", "blasted"]
    if any(c not in cols for c in need) or target is None or over is None:
        return []
    y, z = floats(cols["y"]), floats(cols["z"])
    dwell = floats(cols["dwell_s_per_m2"])
    region = [v == "1" for v in cols["in_region"]]
    if not y:
        skip(out_dir, "coverage.png", "coverage.csv has no voxel")
        return []
    # Only the part of the face around the region (the whole girder is metres long).
    ry = [y[i] for i in range(len(y)) if region[i]]
    rz = [z[i] for i in range(len(z)) if region[i]]
    if not ry:
        skip(out_dir, "coverage.png", "no voxel of coverage.csv lies in the selected region")
        return []
    margin = 0.12
    lo_y, hi_y, lo_z, hi_z = min(ry) - margin, max(ry) + margin, min(rz) - margin, max(rz) + margin
    near = [i for i in range(len(y)) if lo_y <= y[i] <= hi_y and lo_z <= z[i] <= hi_z]
    fig, ax = plt.subplots(figsize=(8, 5))
    groups = [("unblasted (dwell < target)", "tab:red", lambda d: d < target),
              ("blasted", "tab:green", lambda d: target <= d <= over),
              ("over-blasted (> %.0f s/m²)" % over, "tab:purple", lambda d: d > over)]
    for label, colour, pick in groups:
        idx = [i for i in near if pick(dwell[i])]
        if idx:
            ax.scatter([y[i] for i in idx], [z[i] for i in idx], s=30, marker="s", color=colour, label=f"{label}: {len(idx)}",
                       linewidths=0)
    y0, y1, z0, z1 = box if box else (min(ry), max(ry), min(rz), max(rz))
    ax.add_patch(plt.Rectangle((y0, z0), y1 - y0, z1 - z0, fill=False, lw=1.2, ls="--", color="k", label="selected region"))
    inside = [i for i in range(len(y)) if region[i]]
    blasted = sum(1 for i in inside if dwell[i] >= target)
    ax.set_aspect("equal", adjustable="datalim")
    label_axes(ax, "y (m)", "z (m)",
               "Blast coverage of the web's blast voxels, seen from the robot (target %.0f s/m²):\n"
               "selected region %.1f %% blasted (%d of %d voxels)" % (target, 100.0 * blasted / len(inside), blasted, len(inside)),
               legend=dict(fontsize=7, loc="upper right"), title_size=9)
    return [save_figure(fig, out_dir, "coverage.png")]


TELEOP_MODES = {0: "not in Teleop", 1: "position", 2: "orientation", 3: "stream-length", 4: "six-dof"}
NOZZLE_EXIT_TO_BEND_M = 0.097  # the nozzle drawn from the spot back to its bend: 97 mm + the stream (q7)


def plot_teleop(out_dir):
    """RUN_DIR/teleop.csv (the teleop-mode scenarios: the robot as the mock controller moved it, every 5 ms)
    -> teleop_modes.png in the style of Fig. 3.28: (a) the spot's path with the nozzle drawn along it, in the
    plane of the turn, relative to where the spot was when the operator acted (phase 1 starts); (b) the
    nozzle's turn from that moment; (c) the spot's drift from it; the teleop mode shaded over time.
    Returns the paths written ([] without teleop.csv)."""
    path = os.path.join(out_dir, "teleop.csv")
    if not os.path.exists(path):
        return []
    _, c = read_csv(path)
    t = [v * 1e-9 for v in floats(c["time_ns"])]
    phase = [int(v) for v in c["phase"]]
    mode = [int(v) for v in c["teleop_mode"]]
    p = list(zip(*[floats(c[f"spot_{a}_m"]) for a in "xyz"]))
    n = list(zip(*[floats(c[f"nozzle_{a}"]) for a in "xyz"]))
    q7 = floats(c["q7_m"])
    if 1 not in phase:
        raise ValueError(f"{path}: no row with phase 1 (the operator's action)")
    k0 = phase.index(1)
    p0, n0 = p[k0], n[k0]

    def sub(a, b):
        return tuple(x - y for x, y in zip(a, b))

    def dot(a, b):
        return sum(x * y for x, y in zip(a, b))

    def unit(a):
        m = math.sqrt(dot(a, a))
        return tuple(x / m for x in a) if m > 0 else None

    # The plane of the turn: u along the nozzle at the action, v along the turn's largest perpendicular part.
    u = unit(n0)
    v = None
    best = 0.0
    for k in range(k0, len(n)):
        w = sub(n[k], tuple(dot(n[k], u) * x for x in u))
        m = math.sqrt(dot(w, w))
        if m > best:
            best, v = m, unit(w)
    if v is None:  # no turn at all (a negative control): any direction perpendicular to u
        v = unit((u[1], -u[0], 0.0)) or (1.0, 0.0, 0.0)
    turn = [math.degrees(math.acos(max(-1.0, min(1.0, dot(n[k], n0))))) for k in range(len(n))]
    drift = [math.sqrt(dot(sub(p[k], p0), sub(p[k], p0))) * 1e3 for k in range(len(p))]

    fig = plt.figure(figsize=(13, 4.8))
    ax_path = fig.add_subplot(1, 3, 1)
    ax_turn = fig.add_subplot(1, 3, 2)
    ax_drift = fig.add_subplot(1, 3, 3)
    # (a) the nozzle every 0.25 s from the action on, from the spot back to the bend, coloured by time.
    cmap = plt.get_cmap("viridis")
    idx = [k for k in range(k0, len(p)) if (k - k0) % 50 == 0]
    for k in idx:
        rel = sub(p[k], p0)
        su, sv = dot(rel, u) * 1e3, dot(rel, v) * 1e3
        length = (NOZZLE_EXIT_TO_BEND_M + q7[k]) * 1e3
        bu, bv = su - length * dot(n[k], u), sv - length * dot(n[k], v)
        colour = cmap((k - k0) / max(1, len(p) - 1 - k0))
        ax_path.plot([bv, sv], [bu, su], lw=0.9, color=colour)
    ax_path.plot([dot(sub(p[k], p0), v) * 1e3 for k in range(k0, len(p))],
                 [dot(sub(p[k], p0), u) * 1e3 for k in range(k0, len(p))], "r-", lw=1.2, label="spot")
    ax_path.plot([0.0], [0.0], "ko", ms=4, label="spot at the action")
    ax_path.set_aspect("equal", adjustable="datalim")
    label_axes(ax_path, "across: turn direction (mm)", "along the stream at the action (mm)",
               "(a) nozzle (bend → spot) every 0.25 s, dark → light", legend=dict(fontsize=7), title_size=9)

    def shade(ax):
        colours = {1: None, 2: "tab:orange", 3: "tab:green", 4: "tab:purple", 0: "0.85"}
        start = 0
        for k in range(1, len(mode) + 1):
            if k == len(mode) or mode[k] != mode[start]:
                col = colours.get(mode[start])
                if col is not None:
                    ax.axvspan(t[start], t[k - 1], color=col, alpha=0.15, lw=0,
                               label=TELEOP_MODES.get(mode[start], str(mode[start])))
                start = k
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))
        ax.legend(unique.values(), unique.keys(), fontsize=7)

    ax_turn.plot(t, turn, lw=1.0)
    ax_turn.axvline(t[k0], color="k", lw=0.6, ls=":")
    label_axes(ax_turn, "time (s)", "nozzle turn from the action (deg)", "(b) stream direction", title_size=9)
    shade(ax_turn)
    ax_drift.plot(t, drift, lw=1.0, color="tab:red")
    ax_drift.axvline(t[k0], color="k", lw=0.6, ls=":")
    label_axes(ax_drift, "time (s)", "spot drift from the action (mm)", "(c) blasting spot", title_size=9)
    shade(ax_drift)
    return [save_figure(fig, out_dir, "teleop_modes.png", dict(left=0.06, right=0.98, bottom=0.12, top=0.9, wspace=0.3))]


def plot_haptic_force(out_dir, t_all, cols):
    """|F_h| (force_haptic_x/y/z) over time in N (kgf on the right axis), Fig. 4.24/4.34."""
    fx, fy, fz = (floats(cols[f"force_haptic_{a}"]) for a in "xyz")
    mag = [math.sqrt(x * x + y * y + z * z) for x, y, z in zip(fx, fy, fz)]
    if not varies(mag):
        return skip(out_dir, "haptic_force.png", "no haptic force was rendered (|F_h| constant throughout)")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t_all, mag, lw=0.8)
    label_axes(ax, "time (s)", "|F_h| (N)", "Haptic force over time")
    force_axes(ax)
    return save_figure(fig, out_dir, "haptic_force.png")


def plot_ee_speed_mps(out_dir, t_all, cols):
    """The link tests' ee_speed_mps over time (m/s), Fig. 3.27/4.35."""
    if not varies(floats(cols["ee_speed_mps"])):
        return skip(out_dir, "ee_speed.png", "the end-effector speed never varied (the arm did not move)")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t_all, floats(cols["ee_speed_mps"]), lw=0.8)
    label_axes(ax, "time (s)", "end-effector speed (m/s)", "End-effector speed")
    return save_figure(fig, out_dir, "ee_speed.png")


def plot_cursor_scatter(out_dir, cols):
    """Fig. 5.34 right: the cursor (cursor_u_mm, cursor_v_mm) around the track, one colour per case."""
    fig, ax = plt.subplots(figsize=(6, 6))
    groups = cols.get("case", ["all"] * len(cols["cursor_u_mm"]))
    for g in in_order_of_appearance(groups)[:8]:
        idx = [i for i, x in enumerate(groups) if x == g]
        ax.plot([float(cols["cursor_u_mm"][i]) for i in idx], [float(cols["cursor_v_mm"][i]) for i in idx], ".",
                ms=1, label=g)
    if "track_radius_mm" in cols and cols["track_radius_mm"]:
        r = float(cols["track_radius_mm"][0])
        th = [2 * math.pi * i / 360 for i in range(361)]
        ax.plot([r * math.cos(a) for a in th], [r * math.sin(a) for a in th], "k-", lw=0.8)
    ax.set_aspect("equal")
    label_axes(ax, "u (mm)", "v (mm)", "Cursor scatter around the track", legend=dict(fontsize=6, markerscale=6),
               grid=False)
    return save_figure(fig, out_dir, "cursor_scatter.png")


def plot_run_dir(out_dir):
    """Every plot OUT_DIR/telemetry.csv's columns (and workspace.csv) allow; the paths written, or None
    when telemetry.csv cannot be read."""
    path = os.path.join(out_dir, "telemetry.csv")
    try:
        header, cols = read_csv(path)
        t_all = time_axis(cols)
    except OSError as e:  # (its message names the file)
        print(f"plot_run.py: {e}", file=sys.stderr)
        return None
    except ValueError as e:
        print(f"plot_run.py: {path}: {e}", file=sys.stderr)
        return None
    SKIPPED.clear()
    written = []
    jc = joint_columns(header)
    if jc and "run" in cols and "ee_position_x" in cols:
        pass  # SimWorld runs folded into one CSV (fig-3-27/3-28/4-15): the ee_* plots below tell them apart
    elif jc and "run" in cols:
        for run, idx in split_runs(cols, len(t_all)):
            sub = {k: [v[i] for i in idx] for k, v in cols.items()}
            t = [t_all[i] for i in idx]
            written.append(plot_joints(out_dir, run, t, sub, jc))
            written.append(plot_delay(out_dir, run, t, sub, jc))
    elif jc:
        written.append(plot_joints(out_dir, "run", t_all, cols, jc))
    if all(f"force_haptic_{a}" in cols for a in "xyz"):
        written.append(plot_haptic_force(out_dir, t_all, cols))
    if "ee_speed_mps" in cols:
        written.append(plot_ee_speed_mps(out_dir, t_all, cols))
    if "ee_speed" in cols:
        written.append(plot_sim_ee_speed(out_dir, t_all, cols))
    if all(f"ee_position_{a}" in cols for a in "xyz"):
        written.append(plot_ee_trajectory(out_dir, cols))
    if all(f"ee_direction_{a}" in cols and f"target_direction_{a}" in cols for a in "xyz"):
        name = plot_ee_orientation(out_dir, t_all, cols)
        if name:
            written.append(name)
    if "clearance_link_1" in cols and "run" in cols:
        written.append(plot_clearance(out_dir, t_all, cols))
    if "cursor_u_mm" in cols and "cursor_v_mm" in cols:
        written.append(plot_cursor_scatter(out_dir, cols))
    if "haptic_force_n" in cols and "ee_speed_mps" in cols:
        written.append(plot_force_speed(out_dir, cols))
    try:
        written.extend(plot_workspace(out_dir))
    except (OSError, ValueError) as e:
        print(f"plot_run.py: workspace.csv: {e}", file=sys.stderr)
    try:
        written.extend(plot_coverage(out_dir))
    except (OSError, ValueError) as e:
        print(f"plot_run.py: coverage.csv: {e}", file=sys.stderr)
    try:
        written.extend(plot_teleop(out_dir))
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_run.py: teleop.csv: {e}", file=sys.stderr)
    note_skipped(out_dir)
    return [w for w in written if w]


REPORT_SECTION = "## Plots not written"


def note_skipped(out_dir):
    """Prints the plots left out and why, and writes them into out_dir/report.md (replacing an earlier
    section of this script), so the report says why a plot it may name is absent."""
    for name, why in SKIPPED:
        print(f"  plot {os.path.join(out_dir, name)}: not written: {why}")
    report = os.path.join(out_dir, "report.md")
    if not os.path.exists(report):
        return
    with open(report, encoding="utf-8") as f:
        text = f.read()
    cut = text.find(REPORT_SECTION)
    if cut >= 0:
        text = text[:cut].rstrip("\n") + "\n"
    if SKIPPED:
        text += f"\n{REPORT_SECTION}\n\n" + "".join(f"- {name}: {why}\n" for name, why in SKIPPED)
    with open(report, "w", encoding="utf-8") as f:
        f.write(text)


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    unreadable = 0
    for out_dir in argv[1:]:
        written = plot_run_dir(out_dir)
        if written is None:
            unreadable += 1
            continue
        for w in written:
            print(f"  plot {w}")
        if not written:
            print(f"  plot_run.py: no plottable columns in {os.path.join(out_dir, 'telemetry.csv')}")
        sys.stdout.flush()  # (vf2hil's own output and ours share the terminal)
    return 1 if unreadable else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
