#!/usr/bin/env python3
"""The paper's Fig. 7 from two `coflow run` folders of the same scenario: the paper's
method (planner: {method: hpf}) against its DMP baseline (planner: {method: dmp}).

Draws payload speed against v_max (arrival times marked), the control input (highest
rotor speed over omega_max, the paper's "closely related to the maximum motor speed"),
the internal force over time and against the payload's distance to the nearest obstacle
surface; and checks the paper's four claims one by one (DMPs arrive sooner, break v_max,
need larger control inputs, give a larger internal force near the obstacle), printing a
markdown table (also written next to the figure as .md).

Usage: compare_runs.py HPF_DIR DMP_DIR --out FIG.png [--labels A B] [--near M]
  --near: "near the obstacle" = payload within M metres of an obstacle's physical surface
          (default: the scenario's sensing range, i.e. while the obstacle is known)
Needs Debian's python3-matplotlib and python3-yaml.
"""
import argparse
import json
import math
import os
import sys

from coflow_csv import read_rows
from coflow_legend import place_legend


def load(d):
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    rows = read_rows(os.path.join(d, "truth.csv"), "compare_runs.py")
    import yaml
    with open(summary["scenario_file"]) as f:
        sc = yaml.safe_load(f)
    col = lambda k: [r[k] for r in rows]
    t = col("t")
    speed = [math.hypot(a, b) for a, b in zip(col("payload_vx"), col("payload_vy"))]
    px, py = col("payload_x"), col("payload_y")
    obs = sc.get("obstacles") or []
    team = sc["team"]
    n = team["agents"]
    # Inflated as the planner sees it (scenario::inflated_radius_m): the payload is the
    # centroid, so "near" is measured to that surface.
    extra = team["grasp_distance"] / (2 * math.sin(math.pi / max(n, 2))) + team["robot_radius"] + \
        sc.get("obstacle_margin", 0.1)
    dist, phys = [], []
    for x, y in zip(px, py):
        d = min((math.hypot(x - o["center"][0], y - o["center"][1]) - o["radius"] for o in obs),
                default=float("inf"))
        phys.append(d)
        dist.append(d - extra)
    # The commanded (setpoint) speed, differentiated from the recorded setpoint.
    sx, sy = col("setpoint_x"), col("setpoint_y")
    sp_speed = [0.0]
    for i in range(1, len(t)):
        dt = t[i] - t[i - 1]
        v = math.hypot(sx[i] - sx[i - 1], sy[i] - sy[i - 1]) / dt if dt > 0 else 0.0
        sp_speed.append(v if math.isfinite(v) else 0.0)
    return {"summary": summary, "scenario": sc, "t": t, "speed": speed, "x": px, "y": py,
            "setpoint_speed": sp_speed,
            "force": col("internal_force_n"), "rotor": col("max_rotor_speed_ratio"), "dist": dist,
            "phys": phys, "sensing_m": sc.get("sensing_range", 2.0)}


def pct(vals, q):
    v = sorted(vals)
    if not v:
        return float("nan")
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))]


def metrics(run, near_m):
    s = run["summary"]
    # Near the obstacle: within `near_m` of a physical surface (default: the sensing range,
    # i.e. while the obstacle is known and being passed).
    reach = run["sensing_m"] if near_m is None else near_m
    near = [f for f, d in zip(run["force"], run["phys"]) if d <= reach]
    goal = run["scenario"]["goal"]
    within = [t for t, x, y in zip(run["t"], run["x"], run["y"]) if math.hypot(x - goal[0], y - goal[1]) <= 0.1]
    return {
        "arrival_time_s": s.get("arrival_time_s", float("nan")),
        "within_10cm_s": within[0] if within else float("nan"),
        "reached": s.get("reached"),
        "max_speed_mps": max(run["speed"]),
        "max_setpoint_speed_mps": max(run["setpoint_speed"]),
        "rotor_max": max(run["rotor"]),
        "rotor_p95": pct(run["rotor"], 0.95),
        "force_max_n": max(run["force"]),
        "force_near_max_n": max(near) if near else float("nan"),
        "force_near_p95_n": pct(near, 0.95),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("hpf_dir")
    ap.add_argument("dmp_dir")
    ap.add_argument("--out", required=True)
    ap.add_argument("--labels", nargs=2, default=["hpf", "dmp"])
    ap.add_argument("--near", type=float, default=None)
    a = ap.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        runs = [load(a.hpf_dir), load(a.dmp_dir)]
    except ImportError as e:
        print(f"compare_runs.py: {e}", file=sys.stderr)
        return 4
    except (OSError, KeyError, ValueError) as e:
        print(f"compare_runs.py: {e}", file=sys.stderr)
        return 2
    v_max = runs[0]["scenario"]["constraints"]["v_max"]
    m = [metrics(r, a.near) for r in runs]
    styles = [("tab:blue", "-"), ("tab:red", "--")]

    fig, axes = plt.subplots(2, 2, figsize=(13, 8))
    ax = axes[0][0]
    for r, lab, (c, ls), mm in zip(runs, a.labels, styles, m):
        ax.plot(r["t"], r["speed"], color=c, ls=ls, label=lab)
        ax.axvline(mm["arrival_time_s"], color=c, ls=":", lw=1)
    ax.axhline(v_max, color="k", ls="-.", lw=1, label="$v_{max}$")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("payload speed [m/s]")
    ax.set_title("(a) velocity constraint (dotted: arrival)")
    ax = axes[0][1]
    for r, lab, (c, ls) in zip(runs, a.labels, styles):
        ax.plot(r["t"], r["rotor"], color=c, ls=ls, label=lab)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("max rotor speed / $\\omega_{max}$")
    ax.set_title("(b) control input")
    ax = axes[1][0]
    for r, lab, (c, ls) in zip(runs, a.labels, styles):
        ax.plot(r["t"], r["force"], color=c, ls=ls, label=lab)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("internal force [N]")
    ax.set_title("(c) internal force")
    ax = axes[1][1]
    for r, lab, (c, ls) in zip(runs, a.labels, styles):
        ax.plot(r["dist"], r["force"], color=c, ls=ls, lw=0.8, label=lab)
    near_m = runs[0]["sensing_m"] if a.near is None else a.near
    ax.axvline(near_m - (runs[0]["phys"][0] - runs[0]["dist"][0]), color="k", ls=":", lw=1,
               label="near (--near, to the physical surface)")
    ax.set_xlabel("payload to nearest inflated obstacle surface [m]")
    ax.set_ylabel("internal force [N]")
    ax.set_title("(d) internal force against distance to the obstacle")
    fig.suptitle("%s: %s vs %s" % (runs[0]["scenario"].get("name", ""), a.labels[0], a.labels[1]))
    fig.tight_layout()
    for ax in axes.flat:  # last: where each covers no curve of the final layout
        place_legend(ax)
    fig.savefig(a.out, dpi=110, bbox_inches="tight")

    h, d = m
    claims = [
        ("DMPs arrive sooner", d["arrival_time_s"] < h["arrival_time_s"],
         "arrival %.2f s vs %.2f s (payload within 10 cm of the goal: %.2f s vs %.2f s)"
         % (d["arrival_time_s"], h["arrival_time_s"], d["within_10cm_s"], h["within_10cm_s"])),
        ("DMPs break v_max (the paper's method does not)",
         d["max_setpoint_speed_mps"] > v_max * (1 + 1e-6) and h["max_setpoint_speed_mps"] <= v_max * (1 + 1e-6),
         "max setpoint speed %.3f vs %.3f m/s (payload %.3f vs %.3f), v_max %.3f"
         % (d["max_setpoint_speed_mps"], h["max_setpoint_speed_mps"], d["max_speed_mps"],
            h["max_speed_mps"], v_max)),
        ("DMPs need larger control inputs",
         d["rotor_max"] > h["rotor_max"] and d["rotor_p95"] >= h["rotor_p95"],
         "max rotor ratio %.3f vs %.3f, p95 %.3f vs %.3f"
         % (d["rotor_max"], h["rotor_max"], d["rotor_p95"], h["rotor_p95"])),
        ("DMPs give a larger internal force near the obstacle",
         d["force_near_max_n"] > h["force_near_max_n"],
         "max within %.1f m of a physical surface %.3f vs %.3f N (p95 %.3f vs %.3f)"
         % (runs[0]["sensing_m"] if a.near is None else a.near, d["force_near_max_n"], h["force_near_max_n"], d["force_near_p95_n"], h["force_near_p95_n"])),
    ]
    lines = ["| claim (paper Sec. IV, Fig. 7) | holds here | %s vs %s |" % (a.labels[1], a.labels[0]),
             "|---|---|---|"]
    for text, ok, detail in claims:
        lines.append("| %s | %s | %s |" % (text, "yes" if ok else "no", detail))
    table = "\n".join(lines) + "\n"
    print(table, end="")
    with open(os.path.splitext(a.out)[0] + ".md", "w") as f:
        f.write(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
