#!/usr/bin/python3
"""GIVEN plans of every shipped scenario, a small comparison and a lockstep run of the short
hop WHEN the plot scripts draw them THEN no legend's box crosses a plotted curve of any axes, in display
coordinates (coflow_legend.covered). Also: a legend put on the data is seen as covering it.

Usage: plot_legend_test.py --coflow BIN --tools DIR --source DIR (ctest runs it inside a
network namespace; the run is on loopback DDS). Exit 0 pass, 1 fail, 77 skipped.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

failures = []


def check(what, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + what + (": " + detail if detail and not ok else ""))
    if not ok:
        failures.append(what)


def render(module, argv):
    """Runs the script's main() with argv; returns [(figure, covered(figure))] of each save."""
    import matplotlib.figure
    import coflow_legend

    saved = []
    original = matplotlib.figure.Figure.savefig

    def recording(fig, *a, **k):
        original(fig, *a, **k)
        saved.append((fig, coflow_legend.covered(fig)))

    matplotlib.figure.Figure.savefig = recording
    old_argv = sys.argv
    try:
        sys.argv = [module.__file__] + argv
        rc = module.main()
    finally:
        sys.argv = old_argv
        matplotlib.figure.Figure.savefig = original
    return rc, saved


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--coflow", required=True)
    ap.add_argument("--tools", required=True)
    ap.add_argument("--source", required=True)
    a = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import yaml  # noqa: F401  (plot_run reads the scenario)
    except ImportError as e:
        print(f"skipped: {e}")
        return 77
    sys.path.insert(0, a.tools)
    import coflow_legend
    import plot_compare
    import plot_force
    import plot_plan
    import plot_run
    import matplotlib.pyplot as plt

    # The check itself can fail: a legend in the middle of a diagonal is caught.
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1], label="diagonal")
    ax.legend(loc="center")
    check("a legend on the curve is seen", coflow_legend.covered(fig) != [])
    plt.close(fig)

    with tempfile.TemporaryDirectory() as tmp:
        scenarios = sorted(glob.glob(os.path.join(a.source, "deploy/scenarios/*.yaml")))
        check("shipped scenarios found", len(scenarios) >= 4, str(scenarios))
        for sc in scenarios:
            name = os.path.splitext(os.path.basename(sc))[0]
            out = os.path.join(tmp, "plan_" + name)
            p = subprocess.run([a.coflow, "plan", "--scenario", sc, "--out", out, "--no-plot"],
                               capture_output=True, text=True)
            check(f"coflow plan {name}", p.returncode == 0, p.stderr)
            if p.returncode != 0:
                continue
            rc, saved = render(plot_plan, ["--csv", os.path.join(out, "centroid.csv"), "--summary",
                                           os.path.join(out, "summary.json"), "--out",
                                           os.path.join(out, "plan.png")])
            check(f"plot_plan {name} drew one figure", rc == 0 and len(saved) == 1)
            for _, cov in saved:
                check(f"plot_plan {name}: no legend covers data", cov == [], str(cov))

        # The comparison's paths: the paper's three scenarios and a random one, every planner.
        cmp = os.path.join(tmp, "compare")
        p = subprocess.run([a.coflow, "compare", "--scenarios", os.path.join(tmp, "sc"), "--out",
                            cmp, "--count", "1", "--seed", "1", "--no-plot"],
                           capture_output=True, text=True, timeout=240)
        check("coflow compare", p.returncode == 0, p.stderr[-2000:])
        if p.returncode == 0:
            with open(os.path.join(cmp, "summary.json")) as f:
                scenarios_compared = len(json.load(f)["scenario_list"])
            rc, saved = render(plot_compare, [cmp])
            check("plot_compare drew each scenario's paths and the distributions",
                  rc == 0 and scenarios_compared >= 3 and len(saved) == scenarios_compared + 1,
                  f"{len(saved)} figures, {scenarios_compared} scenarios")
            for _, cov in saved:
                check("plot_compare: no legend covers data", cov == [], str(cov))

        run = os.path.join(tmp, "run")
        hop = os.path.join(a.source, "tests/system/short_hop.yaml")
        p = subprocess.run([a.coflow, "run", "--scenario", hop, "--out", run, "--clock", "lockstep",
                            "--name", "plot-legend-test"], capture_output=True, text=True,
                           timeout=240)
        check("coflow run short_hop", p.returncode == 0, p.stderr[-2000:])
        if p.returncode == 0:
            rc, saved = render(plot_run, [run])
            check("plot_run drew one figure", rc == 0 and len(saved) == 1)
            for _, cov in saved:
                check("plot_run: no legend covers data", cov == [], str(cov))
            rc, saved = render(plot_force, [run, run, "--labels", "a", "b", "--out",
                                            os.path.join(tmp, "force.png")])
            check("plot_force drew one figure", rc == 0 and len(saved) == 1)
            for _, cov in saved:
                check("plot_force: no legend covers data", cov == [], str(cov))
    print(f"{len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
