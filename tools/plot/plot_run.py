#!/usr/bin/env python3
"""Plot a `coflow run` folder like the paper's figures 6-8: top view with obstacles
(physical and inflated) and the paths of every agent and the payload; payload speed and
commanded curvature with their limits; internal force and payload altitude; rotor speed
against omega_max. The failsafe mode changes of the agents (summary.json "agents") are
marked on the speed plot.

Usage: plot_run.py DIR  (reads DIR/truth.csv, DIR/summary.json and the scenario file named
in it; writes DIR/run.png). Needs Debian's python3-matplotlib and python3-yaml.
"""
import json
import math
import os
import sys

from coflow_csv import CsvError, read_rows
from coflow_legend import place_legend


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.patches import Circle
        import yaml
    except ImportError as e:
        print(f"plot_run.py: {e}", file=sys.stderr)
        return 4
    try:
        with open(os.path.join(d, "summary.json")) as f:
            summary = json.load(f)
        rows = read_rows(os.path.join(d, "truth.csv"), "plot_run.py")
        with open(summary["scenario_file"]) as f:
            sc = yaml.safe_load(f)
    except (OSError, KeyError, ValueError, CsvError) as e:
        print(f"plot_run.py: {d}: {e}", file=sys.stderr)
        return 2
    if not rows:
        print(f"plot_run.py: {d}: truth.csv has no rows", file=sys.stderr)
        return 2
    col = lambda k: [r[k] for r in rows]
    t = col("t")
    n = sc["team"]["agents"]
    team = sc["team"]
    formation_r = team["grasp_distance"] / (2 * math.sin(math.pi / max(n, 2)))
    margin = sc.get("obstacle_margin", 0.1)
    v_max = sc["constraints"]["v_max"]
    k_max = sc["constraints"]["kappa_max"]

    fig = plt.figure(figsize=(14, 8))
    ax = fig.add_subplot(2, 3, (1, 3))
    top = ax
    for o in sc.get("obstacles", []) or []:
        c, r = o["center"], o["radius"]
        ax.add_patch(Circle(c, r, color="0.3"))
        ax.add_patch(Circle(c, r + formation_r + team["robot_radius"] + margin, fill=False,
                            ls="--", color="0.3"))
    for i in range(1, n + 1):
        ax.plot(col(f"agent{i}_x"), col(f"agent{i}_y"), lw=1, label=f"agent {i}")
    ax.plot(col("payload_x"), col("payload_y"), "k", lw=2, label="payload")
    sx = [r["setpoint_x"] for r in rows if not math.isnan(r["setpoint_x"])]
    sy = [r["setpoint_y"] for r in rows if not math.isnan(r["setpoint_y"])]
    ax.plot(sx, sy, "m:", lw=1.5, label="centroid setpoint $x_c^f$")
    ax.plot(*sc["start"], "go")
    ax.plot(*sc["goal"], "r*", ms=12)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if summary.get("reached"):
        outcome = f"arrival {summary.get('arrival_time_s', 0):.1f} s"
    elif summary.get("end") == "landed":
        outcome = f"landed at {summary.get('landed_at_s', 0):.1f} s"
    else:
        outcome = "not reached"
    ax.set_title(f"{sc.get('name', '')}: reached={summary.get('reached')} {outcome}, "
                 f"min clearance {float('nan') if summary.get('min_clearance_m') is None else summary['min_clearance_m']:.2f} m")

    ax = fig.add_subplot(2, 3, 4)
    speed_ax = ax
    speed = [math.hypot(a, b) for a, b in zip(col("payload_vx"), col("payload_vy"))]
    ax.plot(t, speed, label="payload speed")
    ax.axhline(v_max, color="r", ls="--", label="$v_{max}$")
    # As the planner's max_kappa: not counted below kappa_min_speed (0.02 m/s), where a
    # path's curvature from v x a / |v|^3 is the start's and stop's rounding.
    sx, sy = col("setpoint_x"), col("setpoint_y")
    kap = []
    for i, r in enumerate(rows):
        j, k = max(i - 1, 0), min(i + 1, len(rows) - 1)
        dt = t[k] - t[j]
        v = math.hypot(sx[k] - sx[j], sy[k] - sy[j]) / dt if dt > 0 else 0.0
        kap.append(abs(r["setpoint_kappa"]) if v >= 0.02 else float("nan"))
    ax2 = ax.twinx()
    kappa_ax = ax2
    ax2.plot(t, kap, "m", lw=0.8, label="|kappa| setpoint")
    ax2.axhline(k_max, color="m", ls=":", label="$\\kappa_{max}$")
    # Failsafe mode changes: t_ns is sim time in lockstep, CLOCK_MONOTONIC on the wall clock
    # (sim time 0 at wall_start_ns).
    colours = {"nominal": "g", "hold": "orange", "land": "r"}
    origin_ns = summary.get("wall_start_ns", 0) if summary.get("clock") == "wall" else 0
    marked = set()
    for a in summary.get("agents") or []:
        for e in (a or {}).get("failsafe_events", []):
            te = 1e-9 * (e["t_ns"] - origin_ns)
            mode = e.get("mode", "")
            if te < 0.05 and mode == "nominal":
                continue  # the start-up handshake
            lbl = f"agents: {mode}" if mode not in marked else None
            marked.add(mode)
            ax.axvline(te, color=colours.get(mode, "k"), lw=0.8, ls="-.", label=lbl)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("speed [m/s]")
    ax2.set_ylabel("curvature [1/m]")

    ax = fig.add_subplot(2, 3, 5)
    ax.plot(t, col("internal_force_n"), label="internal force")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("internal force [N]")
    ax2 = ax.twinx()
    ax2.plot(t, col("payload_z"), "k", lw=0.8, label="payload altitude")
    ax2.set_ylabel("payload altitude [m]")
    force_ax, altitude_ax = ax, ax2

    ax = fig.add_subplot(2, 3, 6)
    ax.plot(t, col("max_rotor_speed_ratio"), label="max $\\omega / \\omega_{max}$")
    ax.axhline(1.0, color="r", ls="--")
    ax.set_ylim(0, 1.1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("rotor speed ratio")
    fig.subplots_adjust(wspace=0.55, hspace=0.3, left=0.06, right=0.97)
    # Last, once the layout and every limit are set: each legend where it covers no curve.
    place_legend(top, fontsize=8)
    place_legend(speed_ax, kappa_ax, fontsize=7)
    place_legend(force_ax, altitude_ax, fontsize=7)
    out = os.path.join(d, "run.png")
    fig.savefig(out, dpi=110, bbox_inches="tight")
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
