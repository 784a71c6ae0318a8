#!/usr/bin/python3
"""The Wi-Fi table (docs/deployment.md) from coflow_wifi_trials' trials.json: one row per
scenario and condition, the clean flights of the same run as the baseline.

  wifi_table.py OUT/trials.json [MORE.json ...] [--weight-n 4.905] [--v-max 0.8] [--plot PNG]

--plot draws each condition's internal force per flight (p99 and max) against the
clean flights', one panel per scenario.
"""
import argparse
import collections
import json
import statistics


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("trials", nargs="+")
    ap.add_argument("--plot")
    ap.add_argument("--weight-n", type=float, default=0.5 * 9.81)
    ap.add_argument("--v-max", type=float, default=0.8)
    a = ap.parse_args()
    flights = [f for t in a.trials for f in json.load(open(t))]
    groups = collections.OrderedDict()
    for f in flights:
        groups.setdefault((f["scenario"], f["condition"]), []).append(f)
    clean = {s: statistics.median(x["internal_force_n"]["p99"] for x in fl)
             for (s, c), fl in groups.items() if c == "clean"}
    print("| scenario | condition | arrived | all agents landed | internal force p99: median "
          "(worst), x clean | max (worst), % of weight | payload speed (worst), over v_max | "
          "agent holds (of them with no input silent past its time-out) | hold after the cut "
          "(worst) | rx per agent computer over the air / in all | rx planner computer |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (s, c), fl in groups.items():
        n = len(fl)
        arrived = sum(1 for x in fl if x["reached"])
        landed = sum(1 for x in fl if x["agents"] and all(g["final_mode"] == "land" for g in x["agents"]))
        p99 = [x["internal_force_n"]["p99"] for x in fl]
        mx = max(x["internal_force_n"]["max"] for x in fl)
        speed = max(x["max_speed_mps"] for x in fl)
        holds = sum(g["holds"] for x in fl for g in x["agents"])
        uncaused = sum(g["holds"] for x in fl for g in x["agents"]
                       if g["holds"] > 0 and g["silences_over_timeout"] == 0)
        cut = [g["hold_after_cut_ms"] for x in fl for g in x["agents"] if g["hold_after_cut_ms"] >= 0]
        traffic = [x["traffic"] for x in fl if x.get("traffic")]
        def rate(keys, field):
            v = [t[k][field] for t in traffic for k in keys if k in t]
            return statistics.median(v) / 1e3 if v else 0.0
        agents = [k for k in (traffic[0].keys() if traffic else []) if int(k) >= 3]
        ratio = statistics.median(p99) / clean[s] if clean.get(s) else 0.0
        print("| %s | %s | %d/%d | %d/%d | %.3f (%.3f) N, %.2fx | %.3f N, %.0f %% | %.3f m/s, %+.1f %% "
              "| %d (%s) | %s | %.0f / %.0f kB/s | %.0f / %.0f kB/s |" % (
                  s, c, arrived, n, landed, n, statistics.median(p99), max(p99), ratio, mx,
                  100.0 * mx / a.weight_n, speed, 100.0 * (speed / a.v_max - 1.0), holds,
                  "none" if uncaused == 0 else "%d uncaused" % uncaused,
                  ("%.0f ms" % max(cut)) if cut else "-",
                  rate(agents, "rx_air_Bps"), rate(agents, "rx_Bps"),
                  rate(["2"], "rx_air_Bps"), rate(["2"], "rx_Bps")))

    if a.plot:
        plot(groups, a.weight_n, a.plot)


def plot(groups, weight_n, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    scenarios = list(collections.OrderedDict((s, None) for s, _ in groups))
    fig, axes = plt.subplots(1, len(scenarios), figsize=(6.5 * len(scenarios), 4.2), squeeze=False)
    for ax, s in zip(axes[0], scenarios):
        conds = [c for (sc, c) in groups if sc == s]
        for i, c in enumerate(conds):
            fl = groups[(s, c)]
            p99 = [x["internal_force_n"]["p99"] for x in fl]
            mx = [x["internal_force_n"]["max"] for x in fl]
            ax.scatter([i - 0.12] * len(p99), p99, s=14, color="tab:blue",
                       label="p99 of a flight" if i == 0 else None)
            ax.scatter([i + 0.12] * len(mx), mx, s=14, color="tab:red", marker="x",
                       label="max of a flight" if i == 0 else None)
        ax.axhline(0.1 * weight_n, color="gray", ls="--", lw=1, label="10 % of the payload's weight")
        ax.set_xticks(range(len(conds)))
        ax.set_xticklabels(conds, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel("internal force [N]")
        ax.set_title(s)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
