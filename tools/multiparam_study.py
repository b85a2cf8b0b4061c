#!/usr/bin/env python3
"""One K-parameter mission against K single-parameter missions (issue 12.1), with
aquafel-experiment on the paper's 10 ground-truth sets (4 ASVs by default):

  multi            one mission of D km per vehicle measuring all K parameters;
  single, D km     K missions of D km each, one parameter each (K times the boat time);
  single, D/K km   K missions of D/K km each (the same total distance as the one mission),
                   exploration shortened in proportion.

Parameter 0's truth is the run's paper truth, parameter k's the paper truth k records after it
(aquafel-experiment --parameters): each run's K parameters are K distinct paper truths. Writes DIR/multiparam.md and DIR/multiparam.json:
per planner and parameter the mean lake MSE and peak error over the 10 truths.

Usage: tools/multiparam_study.py DIR [--parameters 3] [--profile improved]
       [--planners aquafel_federated,aquafel_centralized] [--vehicles 4] [--total-km 20]
       [--exploration-km 10] [--truths FILE] [--map FILE] [--set KEY=VALUE ...]
(defaults: ../shared/reference/ground_truths.jsonl and its ypacarai_grid_100x150.csv, if present)"""
import argparse, json, os, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXPERIMENT = os.environ.get("AQUAFEL_EXPERIMENT", os.path.join(ROOT, "build", "tools", "aquafel-experiment"))


def experiment(out, args, common):
    cmd = [EXPERIMENT, "--out", out, "--quiet"] + common + args
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return json.load(open(os.path.join(out, "summary.json")))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--parameters", type=int, default=3)
    ap.add_argument("--profile", default="improved")
    ap.add_argument("--planners", default="aquafel_federated,aquafel_centralized")
    ap.add_argument("--vehicles", type=int, default=4)
    ap.add_argument("--total-km", type=float, default=20.0)
    ap.add_argument("--exploration-km", type=float, default=10.0)
    ap.add_argument("--truths", default="")
    ap.add_argument("--map", default="", help="default: the paper's grid next to the truths, if there")
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE for every run (aquafel-experiment --set)")
    a = ap.parse_args()
    if a.parameters < 2:
        sys.exit("multiparam_study: --parameters must be >= 2")
    os.makedirs(a.dir, exist_ok=True)
    truths = a.truths or os.path.join(os.path.dirname(ROOT), "shared", "reference", "ground_truths.jsonl")
    common = ["--vehicles", str(a.vehicles), "--profile", a.profile, "--parameters", str(a.parameters)]
    for kv in a.set:
        common += ["--set", kv]
    if os.path.exists(truths):
        common += ["--truths", truths]
    grid = a.map or os.path.join(os.path.dirname(truths), "ypacarai_grid_100x150.csv")
    if os.path.exists(grid):
        common += ["--map", grid]
    K = a.parameters
    rows = {}
    for planner in a.planners.split(","):
        p = ["--planner", planner]
        full = ["--total-km", str(a.total_km), "--exploration-km", str(a.exploration_km)]
        short = ["--total-km", str(a.total_km / K), "--exploration-km", str(a.exploration_km / K)]
        multi = experiment(os.path.join(a.dir, planner, "multi"), p + full, common)["planners"][planner]
        r = {"multi": [(q["mse_lake"]["mean"], q["peak_error"]["mean"]) for q in multi["per_parameter"]],
             "single_full": [], "single_short": []}
        for k in range(K):
            for key, dist in (("single_full", full), ("single_short", short)):
                s = experiment(os.path.join(a.dir, planner, "%s-%d" % (key, k)), p + dist + ["--single-parameter", str(k)],
                               common)["planners"][planner]
                r[key].append((s["mse_lake"]["mean"], s["peak_error"]["mean"]))
        rows[planner] = r
    json.dump({"parameters": K, "profile": a.profile, "vehicles": a.vehicles, "total_km": a.total_km,
               "exploration_km": a.exploration_km, "planners": rows}, open(os.path.join(a.dir, "multiparam.json"), "w"),
              indent=2)
    lines = ["| planner | missions | boat distance | " + " | ".join("p%d MSE lake | p%d peak error" % (k, k) for k in range(K)) +
             " | mean MSE lake |", "|---|---|---|" + "---|" * (2 * K + 1)]
    labels = {"multi": ("1 with %d parameters" % K, "%g km" % a.total_km),
              "single_full": ("%d single" % K, "%d x %g km" % (K, a.total_km)),
              "single_short": ("%d single" % K, "%d x %.3g km" % (K, a.total_km / K))}
    for planner, r in rows.items():
        for key in ("multi", "single_full", "single_short"):
            vals = r[key]
            cells = " | ".join("%.5f | %.5f" % v for v in vals)
            lines.append("| %s | %s | %s | %s | %.5f |" % (planner, labels[key][0], labels[key][1], cells,
                                                            sum(v[0] for v in vals) / K))
    table = "\n".join(lines) + "\n"
    open(os.path.join(a.dir, "multiparam.md"), "w").write(table)
    print(table)


if __name__ == "__main__":
    main()
