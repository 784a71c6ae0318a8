#!/usr/bin/env python3
"""Figures of `coflow compare`: overlaid flown paths per scenario (paths_<name>.png) and
the distributions over the whole set (distributions.png). Usage: plot_compare.py OUT_DIR"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from coflow_legend import place_legend  # noqa: E402

COLORS = {"hpf": "tab:blue", "dmp": "tab:red", "apf": "tab:green", "rrtstar": "tab:purple",
          "hpf_printed": "tab:gray"}
ORDER = ["hpf", "dmp", "apf", "rrtstar", "hpf_printed"]


def read_paths(path):
    out = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            d = out.setdefault(row["method"], {"t": [], "x": [], "y": [], "v": []})
            d["t"].append(float(row["t"]))
            d["x"].append(float(row["x"]))
            d["y"].append(float(row["y"]))
            d["v"].append(math.hypot(float(row["vx"]), float(row["vy"])))
    return out


def plot_paths(out_dir, scenario, runs):
    name = scenario["name"]
    # paths_file: the name made safe for a file name (older summaries have none)
    src = os.path.join(out_dir, scenario.get("paths_file", "paths_%s.csv" % name))
    if not os.path.exists(src):
        return
    paths = read_paths(src)
    fig, (ax, axv) = plt.subplots(1, 2, figsize=(13, 4.8), gridspec_kw={"width_ratios": [1.6, 1]})
    # Tracks of moving obstacles over the flights that reached the goal (at most 40 s).
    t_end = min(40.0, max((r.get("flight_time_s", 0) for (s, _), r in runs.items()
                           if s == name and r.get("reached")), default=40.0))
    for o in scenario["obstacles"]:
        c = o["center"]
        if "velocity_mps" in o:
            # A moving obstacle (centre at t = 0): its track, and where it is every 5 s.
            u = o["velocity_mps"]
            ax.plot([c[0], c[0] + u[0] * t_end], [c[1], c[1] + u[1] * t_end], "k:", lw=0.8)
            k = 0
            while 5.0 * k <= t_end:
                ck = (c[0] + u[0] * 5.0 * k, c[1] + u[1] * 5.0 * k)
                ax.add_patch(plt.Circle(ck, o["radius_m"], color="k", alpha=0.15 + 0.45 * (k == 0)))
                ax.add_patch(plt.Circle(ck, o["inflated_radius_m"], color="k", fill=False, ls="--",
                                        lw=0.5, alpha=0.5))
                ax.annotate("%gs" % (5.0 * k), ck, fontsize=6, ha="center", va="center")
                k += 1
            continue
        ax.add_patch(plt.Circle(c, o["radius_m"], color="k", alpha=0.6))
        ax.add_patch(plt.Circle(c, o["inflated_radius_m"], color="k", fill=False, ls="--", lw=0.8))
    ax.plot(*scenario["start"], "ko")
    ax.plot(*scenario["goal"], "k*", ms=12)
    for m in ORDER:
        if m not in paths:
            continue
        r = runs.get((name, m), {})
        tag = "ok" if r.get("success") else ("reached" if r.get("reached") else "not reached")
        label = "%s (%s)" % (m, tag)
        ax.plot(paths[m]["x"], paths[m]["y"], color=COLORS[m], lw=1.4, label=label)
        axv.plot(paths[m]["t"], paths[m]["v"], color=COLORS[m], lw=1.2, label=m)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("%s: flown centroid paths (dashed: inflated obstacles)" % name)
    axv.axhline(scenario["v_max_mps"], color="k", ls=":", lw=1, label="v_max")
    axv.set_xlabel("t [s]")
    axv.set_ylabel("speed [m/s]")
    axv.set_title("speed of the flown setpoint")
    axv.set_xlim(0, max(40.0, min(120.0, max((r.get("flight_time_s", 0) for (s, _), r in runs.items()
                                                   if s == name), default=40.0) * 1.1)))
    fig.tight_layout()
    place_legend(ax, fontsize=8)  # last: where it covers no path of the final layout
    place_legend(axv, fontsize=8)
    fig.savefig(src[:-len(".csv")] + ".png", dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_distributions(out_dir, summary):
    runs = summary["runs"]
    hpf_len = {r["scenario"]: r["path_length_m"] for r in runs if r["method"] == "hpf" and r["reached"]}
    methods = [m for m in ORDER if any(r["method"] == m for r in runs)]
    panels = [
        ("max speed / v_max", lambda r: r["max_speed_mps"] / r["v_max_mps"], False, 1.0),
        ("max |kappa| / kappa_max (flown, v >= 2 cm/s)",
         lambda r: max(r["max_kappa_per_m"], 1e-3) / r["kappa_max_per_m"], True, 1.0),
        ("min clearance to inflated obstacles [m]",
         lambda r: r["min_clearance_m"] if r["min_clearance_m"] is not None else float("nan"), False, 0.0),
        ("flight time [s] (reached)", lambda r: r["flight_time_s"] if r["reached"] else None, False, None),
        ("path length / hpf's (both reached)",
         lambda r: r["path_length_m"] / hpf_len[r["scenario"]]
         if r["reached"] and r["scenario"] in hpf_len else None, False, 1.0),
        ("max setpoint acceleration [m/s^2]", lambda r: r["max_accel_mps2"], True, None),
        ("compute time per replan [ms]", None, True, None),
    ]
    fig, axes = plt.subplots(2, 4, figsize=(17, 8))
    axes = axes.ravel()
    for ax, (title, fn, logy, ref) in zip(axes, panels):
        data = []
        for m in methods:
            if fn is None:
                vals = [v for r in runs if r["method"] == m for v in r["replan_ms"]]
            else:
                vals = [fn(r) for r in runs if r["method"] == m]
            data.append([v for v in vals if v is not None and not math.isnan(v)])
        ax.boxplot([d if d else [float("nan")] for d in data], labels=methods, showfliers=True,
                   flierprops={"markersize": 3})
        if ref is not None:
            ax.axhline(ref, color="r", ls=":", lw=1)
        if logy:
            ax.set_yscale("log")
        ax.set_title(title, fontsize=10)
        ax.tick_params(axis="x", labelrotation=30, labelsize=8)
    ax = axes[len(panels)]
    succ = [sum(1 for r in runs if r["method"] == m and r["success"]) for m in methods]
    n = [sum(1 for r in runs if r["method"] == m) for m in methods]
    ax.bar(methods, [s / max(k, 1) for s, k in zip(succ, n)], color=[COLORS[m] for m in methods])
    ax.set_ylim(0, 1)
    ax.set_title("success (reached, no contact, v and kappa within limits)", fontsize=10)
    ax.tick_params(axis="x", labelrotation=30, labelsize=8)
    fig.suptitle("coflow compare: %d scenarios (%d random, seed %d)"
                 % (summary["scenarios"], summary["random"], summary["seed"]))
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "distributions.png"), dpi=100)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    runs = {(r["scenario"], r["method"]): r for r in summary["runs"]}
    for sc in summary["scenario_list"]:
        plot_paths(out_dir, sc, runs)
    plot_distributions(out_dir, summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
