#!/usr/bin/env python3
"""Plot a `coflow plan` result: top view (real and inflated obstacles, path coloured by
speed) and speed and curvature over time with their limits.

Usage: plot_plan.py --csv DIR/centroid.csv --summary DIR/summary.json --out DIR/plan.png
Needs Debian's python3-matplotlib (run with /usr/bin/python3). Exit 4 when matplotlib
is missing, 2 on bad arguments or unreadable input.
"""
import argparse
import json
import math
import sys

from coflow_csv import CsvError, read_rows
from coflow_legend import place_legend


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.collections import LineCollection
        from matplotlib.patches import Circle
    except ImportError as e:
        print(f"plot_plan.py: matplotlib is not available ({e})", file=sys.stderr)
        return 4
    try:
        with open(args.summary) as f:
            summary = json.load(f)
        rows = read_rows(args.csv, "plot_plan.py")
    except (OSError, ValueError, json.JSONDecodeError, CsvError) as e:
        print(f"plot_plan.py: {e}", file=sys.stderr)
        return 2
    if not rows:
        print("plot_plan.py: empty centroid.csv", file=sys.stderr)
        return 2

    t = [r["t"] for r in rows]
    x = [r["x"] for r in rows]
    y = [r["y"] for r in rows]
    speed = [math.hypot(r["vx"], r["vy"]) for r in rows]
    kappa = [abs(r["kappa"]) for r in rows]
    limits = summary.get("limits", {})
    v_max = limits.get("v_max_mps")
    k_max = limits.get("kappa_max_per_m")
    k_min_speed = limits.get("kappa_min_speed_mps", 0.0)

    fig = plt.figure(figsize=(12, 7.5))
    grid = fig.add_gridspec(2, 2, width_ratios=[1.6, 1.0])
    top = fig.add_subplot(grid[:, 0])
    ax_v = fig.add_subplot(grid[0, 1])
    ax_k = fig.add_subplot(grid[1, 1], sharex=ax_v)

    for o in summary.get("obstacles", []):
        cx, cy = o["center"]
        if "velocity_mps" in o:
            # A moving obstacle (centre at t = 0): its track over the plan, and where it is
            # when the path comes closest to it, with the path's point then.
            ux, uy = o["velocity_mps"]
            d = [math.hypot(x[i] - cx - ux * t[i], y[i] - cy - uy * t[i]) for i in range(len(t))]
            k = min(range(len(d)), key=d.__getitem__)
            top.plot([cx, cx + ux * t[-1]], [cy, cy + uy * t[-1]], ":", color="0.35", lw=1.0)
            top.add_patch(Circle((cx, cy), o["radius_m"], color="0.25", alpha=0.25))
            cx, cy = cx + ux * t[k], cy + uy * t[k]
            top.plot([x[k]], [y[k]], "x", color="k")
            top.annotate("t = %.1f s" % t[k], (cx, cy), fontsize=8, ha="center")
        top.add_patch(Circle((cx, cy), o["inflated_radius_m"], fill=False, ls="--",
                             color="0.35", lw=1.0))
        top.add_patch(Circle((cx, cy), o["radius_m"], color="0.25", alpha=0.8))
    points = list(zip(x, y))
    segments = [[points[i], points[i + 1]] for i in range(len(points) - 1)]
    lc = LineCollection(segments, cmap="viridis", linewidths=2.5)
    lc.set_array(speed[:-1])
    if v_max:
        lc.set_clim(0.0, v_max)
    top.add_collection(lc)
    fig.colorbar(lc, ax=top, label="speed [m/s]", shrink=0.8)
    sx, sy = summary.get("start", [x[0], y[0]])
    gx, gy = summary.get("goal", [x[-1], y[-1]])
    top.plot([sx], [sy], "o", color="tab:green", label="start")
    top.plot([gx], [gy], "*", color="tab:red", ms=12, label="goal")
    top.plot([], [], ls="--", color="0.35", label="inflated obstacle")
    top.set_aspect("equal")
    top.autoscale_view()
    xs = [sx, gx] + x
    ys = [sy, gy] + y
    for o in summary.get("obstacles", []):
        r = o["inflated_radius_m"]
        xs += [o["center"][0] - r, o["center"][0] + r]
        ys += [o["center"][1] - r, o["center"][1] + r]
    pad = 0.5
    top.set_xlim(min(xs) - pad, max(xs) + pad)
    top.set_ylim(min(ys) - pad, max(ys) + pad)
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.grid(True, alpha=0.3)

    ax_v.plot(t, speed, color="tab:blue", lw=1.2)
    if v_max:
        ax_v.axhline(v_max, color="tab:red", ls="--", lw=1.0, label="v_max")
    ax_v.set_ylabel("speed [m/s]")
    ax_v.grid(True, alpha=0.3)

    k_shown = [k if s >= k_min_speed else float("nan") for k, s in zip(kappa, speed)]
    ax_k.plot(t, k_shown, color="tab:purple", lw=1.2)
    if k_max:
        ax_k.axhline(k_max, color="tab:red", ls="--", lw=1.0, label="kappa_max")
        ax_k.set_ylim(0.0, 1.2 * max(k_max, max((k for k in k_shown if k == k), default=0.0)))
    ax_k.set_ylabel("|curvature| [1/m]")
    ax_k.set_xlabel("t [s]")
    ax_k.grid(True, alpha=0.3)

    clearance = summary.get("min_clearance_m")
    title = (f"{summary.get('scenario', '')}: reached={summary.get('reached')}  "
             f"t={summary.get('arrival_time_s', 0.0):.1f} s  "
             f"max v={summary.get('max_speed_mps', 0.0):.3f} m/s  "
             f"max kappa={summary.get('max_kappa', 0.0):.2f} 1/m  "
             + (f"min clearance={clearance:.3f} m" if clearance is not None else ""))
    if summary.get("failure"):
        title += f"\nfailed: {summary['failure']}"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    for ax in (top, ax_v, ax_k):  # last: where each covers no curve of the final layout
        place_legend(ax, fontsize=8)
    fig.savefig(args.out, dpi=110, bbox_inches="tight")
    return 0


if __name__ == "__main__":
    sys.exit(main())
