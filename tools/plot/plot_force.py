#!/usr/bin/env python3
"""Internal force of several `coflow run` folders of one scenario, side by side: over time
and as a distribution (log scale), each labelled with its p50 / p99 / max. Used for the
wall-clock against lockstep figure of docs/results.md ("Internal force on the wall clock").

Usage: plot_force.py RUN_DIR... --labels L... --out FIG.png [--title T]
Needs Debian's python3-matplotlib.
"""
import argparse
import os
import sys

from coflow_csv import CsvError, read_rows
from coflow_legend import place_legend


def quantile(sorted_values, p):
    return sorted_values[min(len(sorted_values) - 1, int(p * len(sorted_values)))]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--labels", nargs="+", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="internal force")
    a = ap.parse_args()
    if len(a.labels) != len(a.runs):
        print("plot_force.py: one label per run folder", file=sys.stderr)
        return 2
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (over_time, dist) = plt.subplots(1, 2, figsize=(12, 4))
    for run, label in zip(a.runs, a.labels):
        try:
            rows = read_rows(os.path.join(run, "truth.csv"), "plot_force.py")
        except (CsvError, OSError) as e:
            print(f"plot_force.py: {e}", file=sys.stderr)
            return 2
        t = [r["t"] for r in rows]
        f = [r["internal_force_n"] for r in rows]
        s = sorted(f)
        text = f"{label} (p50 {quantile(s, 0.5):.3f}, p99 {quantile(s, 0.99):.3f}, max {s[-1]:.3f} N)"
        over_time.plot(t, f, lw=0.8, label=text)
        dist.plot([max(v, 1e-4) for v in s], [i / len(s) for i in range(len(s))], label=label)
    over_time.set_xlabel("t [s]")
    over_time.set_ylabel("internal force [N]")
    over_time.set_title(a.title)
    over_time.grid(alpha=0.3)
    dist.set_xscale("log")
    dist.set_xlabel("internal force [N]")
    dist.set_ylabel("fraction of rows")
    dist.axhline(0.99, ls="--", color="gray", lw=0.8)
    dist.grid(alpha=0.3)
    fig.tight_layout()
    place_legend(over_time, fontsize=8)
    place_legend(dist, fontsize=8)
    fig.savefig(a.out, dpi=90, bbox_inches="tight")
    return 0


if __name__ == "__main__":
    sys.exit(main())
