#!/usr/bin/python3
"""PNG plots from a vf2hil run's telemetry.csv, in the style of the thesis's figures.

    plot_run.py RUN_DIR            (reads RUN_DIR/telemetry.csv, writes RUN_DIR/*.png)

Which plots a run gets depends on the columns its CSV has:
  * q_command_<j>[_deg] and q_<j>[_deg]  -> joints_<run>.png: virtual (dashed) vs actual (solid), Fig. 4.22/4.25/4.28
  * the same, with a `run` column        -> also delay_<run>.png: time delay of J1, Fig. 4.23/4.26
  * force_haptic_x/y/z                   -> haptic_force.png: |F_h| over time in kgf, Fig. 4.24/4.34
  * ee_speed_mps                         -> ee_speed.png, Fig. 3.27/4.35
  * cursor_u_mm / cursor_v_mm (+ track)  -> cursor_scatter.png around the track, Fig. 5.34
  * haptic_force_n + ee_speed_mps (+ case) -> force_speed.png: haptic force vs end-effector speed, Fig. 5.34 left
  * RUN_DIR/workspace.csv (fig-4-12-mapping: cursor/origin/ee, k_sc, cursor_speed_mps, fast)
                                         -> workspace_path.png (Fig. 4.12 style) and workspace_k_sc.png (Fig. 4.13)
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


def plot_force_speed(out_dir, cols):
    """Fig. 5.34 left: the haptic force against the end-effector speed, one colour per case."""
    groups = cols.get("case", ["all"] * len(cols["ee_speed_mps"]))
    names = []
    for g in groups:
        if g not in names:
            names.append(g)
    fig, ax = plt.subplots(figsize=(6, 5))
    for g in names[:8]:
        idx = [i for i, x in enumerate(groups) if x == g]
        ax.plot([float(cols["ee_speed_mps"][i]) for i in idx], [float(cols["haptic_force_n"][i]) / KGF for i in idx],
                ".", ms=1.5, label=g)
    ax.set_xlabel("end-effector speed (m/s)")
    ax.set_ylabel("haptic force (kgf)")
    ax.set_title("Haptic force vs end-effector speed")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6, markerscale=6)
    name = os.path.join(out_dir, "force_speed.png")
    fig.tight_layout()
    fig.savefig(name, dpi=110)
    plt.close(fig)
    return name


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
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_title("Workspace mapping: paths on the I-beam web")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    name = os.path.join(out_dir, "workspace_path.png")
    fig.tight_layout()
    fig.savefig(name, dpi=110)
    plt.close(fig)
    written.append(name)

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
    name = os.path.join(out_dir, "workspace_k_sc.png")
    fig.tight_layout()
    fig.savefig(name, dpi=110)
    plt.close(fig)
    written.append(name)
    return written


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
    if "haptic_force_n" in cols and "ee_speed_mps" in cols:
        written.append(plot_force_speed(out_dir, cols))
    try:
        written.extend(plot_workspace(out_dir))
    except (OSError, ValueError) as e:
        print(f"plot_run.py: workspace.csv: {e}", file=sys.stderr)
    for w in written:
        print(f"  plot {w}")
    if not written:
        print("  plot_run.py: no plottable columns in telemetry.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
