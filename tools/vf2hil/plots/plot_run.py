#!/usr/bin/python3
"""PNG plots from a vf2hil run's telemetry.csv, in the style of the thesis's figures.

    plot_run.py RUN_DIR            (reads RUN_DIR/telemetry.csv, writes RUN_DIR/*.png)

Which plots a run gets depends on the columns its CSV has:
  * q_command_<j>[_deg] and q_<j>[_deg]  -> joints_<run>.png: virtual (dashed) vs actual (solid), Fig. 4.22/4.25/4.28
  * the same, with a `run` column        -> also delay_<run>.png: time delay of J1, Fig. 4.23/4.26
  * force_haptic_x/y/z                   -> haptic_force.png: |F_h| over time in kgf, Fig. 4.24/4.34
  * ee_speed_mps                         -> ee_speed.png, Fig. 3.27/4.35
  * cursor_u_mm / cursor_v_mm (+ track)  -> cursor_scatter.png around the track, Fig. 5.34
Headless (Agg). Needs only python3 + matplotlib (Debian: python3-matplotlib). Exit 0 when every plot
that the columns allow was written; 1 on an unreadable CSV.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

KGF = 9.80665


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty")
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
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"joint angle ({unit})")
    ax.set_title(f"Joint angles, virtual (dashed) and actual (solid) — {tag}")
    ax.grid(True, alpha=0.3)
    ax.legend(ncol=3, fontsize=7)
    name = os.path.join(out_dir, f"joints_{tag}.png")
    fig.tight_layout()
    fig.savefig(name, dpi=110)
    plt.close(fig)
    return name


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
    ax.set_xlabel("time (s)")
    ax.set_ylabel("delay of J1 (s)")
    ax.set_title(f"Time delay, actual behind virtual — {tag}")
    ax.grid(True, alpha=0.3)
    name = os.path.join(out_dir, f"delay_{tag}.png")
    fig.tight_layout()
    fig.savefig(name, dpi=110)
    plt.close(fig)
    return name


def time_axis(cols):
    if "time_ns" in cols:
        return [v * 1e-9 for v in floats(cols["time_ns"])]
    if "t_s" in cols:
        return floats(cols["t_s"])
    raise ValueError("no time_ns or t_s column")


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    out_dir = argv[1]
    path = os.path.join(out_dir, "telemetry.csv")
    try:
        header, cols = read_csv(path)
        t_all = time_axis(cols)
    except (OSError, ValueError) as e:
        print(f"plot_run.py: {e}", file=sys.stderr)
        return 1
    written = []
    jc = joint_columns(header)
    if jc and "run" in cols:
        runs = []
        for r in cols["run"]:
            if r not in runs:
                runs.append(r)
        for run in runs:
            idx = [i for i, r in enumerate(cols["run"]) if r == run]
            sub = {k: [v[i] for i in idx] for k, v in cols.items()}
            t = [t_all[i] for i in idx]
            written.append(plot_joints(out_dir, run, t, sub, jc))
            written.append(plot_delay(out_dir, run, t, sub, jc))
    elif jc:
        written.append(plot_joints(out_dir, "run", t_all, cols, jc))
    if all(f"force_haptic_{a}" in cols for a in "xyz"):
        fx, fy, fz = (floats(cols[f"force_haptic_{a}"]) for a in "xyz")
        mag = [math.sqrt(x * x + y * y + z * z) / KGF for x, y, z in zip(fx, fy, fz)]
        fig, ax = plt.subplots(figsize=(8, 4))
        ax.plot(t_all, mag, lw=0.8)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("|F_h| (kgf)")
        ax.set_title("Haptic force over time")
        ax.grid(True, alpha=0.3)
        name = os.path.join(out_dir, "haptic_force.png")
        fig.tight_layout()
        fig.savefig(name, dpi=110)
        plt.close(fig)
        written.append(name)
    if "ee_speed_mps" in cols:
        fig, ax = plt.subplots(figsize=(8, 4))
        ax.plot(t_all, floats(cols["ee_speed_mps"]), lw=0.8)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("end-effector speed (m/s)")
        ax.set_title("End-effector speed")
        ax.grid(True, alpha=0.3)
        name = os.path.join(out_dir, "ee_speed.png")
        fig.tight_layout()
        fig.savefig(name, dpi=110)
        plt.close(fig)
        written.append(name)
    if "cursor_u_mm" in cols and "cursor_v_mm" in cols:
        fig, ax = plt.subplots(figsize=(6, 6))
        groups = cols.get("case", ["all"] * len(cols["cursor_u_mm"]))
        names = []
        for g in groups:
            if g not in names:
                names.append(g)
        for g in names[:8]:
            idx = [i for i, x in enumerate(groups) if x == g]
            ax.plot([float(cols["cursor_u_mm"][i]) for i in idx], [float(cols["cursor_v_mm"][i]) for i in idx], ".",
                    ms=1, label=g)
        if "track_radius_mm" in cols and cols["track_radius_mm"]:
            r = float(cols["track_radius_mm"][0])
            th = [2 * math.pi * i / 360 for i in range(361)]
            ax.plot([r * math.cos(a) for a in th], [r * math.sin(a) for a in th], "k-", lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlabel("u (mm)")
        ax.set_ylabel("v (mm)")
        ax.set_title("Cursor scatter around the track")
        ax.legend(fontsize=6, markerscale=6)
        name = os.path.join(out_dir, "cursor_scatter.png")
        fig.tight_layout()
        fig.savefig(name, dpi=110)
        plt.close(fig)
        written.append(name)
    for w in written:
        print(f"  plot {w}")
    if not written:
        print("  plot_run.py: no plottable columns in telemetry.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
