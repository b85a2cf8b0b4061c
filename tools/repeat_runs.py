#!/usr/bin/env python3
"""Run one scenario over several mission seeds, with its faults and as its clean twin, and
summarise completion, delivery, metrics and time (issue 8's "10 of 10 runs" measurements).

  tools/repeat_runs.py SCENARIO.yaml --seeds 1-10 --out DIR [--isolate] [--clean] [--runner PATH]

Each run is `aquafel-run` on a copy of the scenario with `seed:` replaced; the copies are written
into DIR with absolute map paths. Prints one line per run and a summary, and writes DIR/runs.json.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time


def seeds_of(text):
    out = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-", 1)
            out.extend(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def scenario_copy(path, seed, out_dir):
    base = os.path.dirname(os.path.abspath(path))
    lines = []
    seen_seed = False
    with open(path) as f:
        for line in f:
            m = re.match(r"^(\s*)(map|ground_truth_file|grid|outline)\s*:\s*(\S+)\s*$", line)
            if m and not os.path.isabs(m.group(3)):
                line = "%s%s: %s\n" % (m.group(1), m.group(2), os.path.normpath(os.path.join(base, m.group(3))))
            if re.match(r"^seed\s*:", line):
                line = "seed: %d\n" % seed
                seen_seed = True
            lines.append(line)
    if not seen_seed:
        lines.append("seed: %d\n" % seed)
    name = os.path.splitext(os.path.basename(path))[0]
    copy = os.path.join(out_dir, "%s-seed%d.yaml" % (name, seed))
    with open(copy, "w") as f:
        f.writelines(lines)
    return copy


def mission_seconds(run_dir):
    try:
        with open(os.path.join(run_dir, "logs", "server.log")) as f:
            for line in f:
                m = re.search(r"mission finished in ([0-9.]+) s", line)
                if m:
                    return float(m.group(1))
    except OSError:
        pass
    return None


def one_run(runner, scenario, run_dir, extra, timeout):
    t0 = time.monotonic()
    with open(run_dir + ".log", "w") as log:
        try:
            rc = subprocess.run([runner, scenario, "--out", run_dir, "--no-figures"] + extra, stdout=log,
                                stderr=subprocess.STDOUT, timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
    row = {"rc": rc, "wall_s": round(time.monotonic() - t0, 2), "mission_s": mission_seconds(run_dir)}
    try:
        with open(os.path.join(run_dir, "report.json")) as f:
            r = json.load(f)
        row.update({"mse_lake": r["metrics"]["mse_lake"], "peak_error": r["metrics"]["peak_error"],
                    "delivery": r.get("delivery", {}), "orphans": len(r.get("orphans", []))})
    except (OSError, KeyError, ValueError):
        pass
    return row


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--seeds", default="1-10")
    ap.add_argument("--out", required=True)
    ap.add_argument("--isolate", action="store_true", help="pass --isolate (needed for loss and partitions)")
    ap.add_argument("--clean", action="store_true", help="also run each seed's clean twin (--no-faults)")
    ap.add_argument("--runner", default=os.path.join(os.path.dirname(__file__), "..", "build", "tools", "aquafel-run"))
    ap.add_argument("--timeout", type=float, default=600.0, help="per run, seconds")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    extra = ["--isolate"] if a.isolate else []
    runs = []
    for seed in seeds_of(a.seeds):
        scenario = scenario_copy(a.scenario, seed, a.out)
        for kind in (["clean"] if a.clean else []) + ["faults"]:
            run_dir = os.path.join(a.out, "seed%d-%s" % (seed, kind))
            row = one_run(a.runner, scenario, run_dir, extra + (["--no-faults"] if kind == "clean" else []), a.timeout)
            row.update({"seed": seed, "kind": kind})
            runs.append(row)
            d = row.get("delivery", {})
            print("seed %2d %-6s rc %-7s wall %6.1f s mission %s mse %s peak %s taken %s lost %s dup %s" % (
                seed, kind, row["rc"], row["wall_s"], row["mission_s"], row.get("mse_lake"), row.get("peak_error"),
                d.get("taken"), d.get("lost"), d.get("duplicates")), flush=True)
    summary = {}
    for kind in ("clean", "faults"):
        rs = [r for r in runs if r["kind"] == kind]
        if not rs:
            continue
        summary[kind] = {
            "runs": len(rs),
            "completed": sum(1 for r in rs if r["rc"] == 0),
            "lost_total": sum(r.get("delivery", {}).get("lost", 0) or 0 for r in rs),
            "median_mse_lake": median(r.get("mse_lake") for r in rs),
            "max_mse_lake": max((r.get("mse_lake") for r in rs if r.get("mse_lake") is not None), default=None),
            "median_peak_error": median(r.get("peak_error") for r in rs),
            "median_wall_s": median(r["wall_s"] for r in rs),
            "median_mission_s": median(r["mission_s"] for r in rs),
        }
    if "clean" in summary and summary["clean"]["median_mse_lake"]:
        summary["max_mse_over_clean_median"] = summary["faults"]["max_mse_lake"] / summary["clean"]["median_mse_lake"]
        summary["wall_ratio"] = summary["faults"]["median_wall_s"] / summary["clean"]["median_wall_s"]
        if summary["clean"]["median_mission_s"] and summary["faults"]["median_mission_s"]:
            summary["mission_ratio"] = summary["faults"]["median_mission_s"] / summary["clean"]["median_mission_s"]
    with open(os.path.join(a.out, "runs.json"), "w") as f:
        json.dump({"scenario": a.scenario, "runs": runs, "summary": summary}, f, indent=1)
    print(json.dumps(summary, indent=1))
    return 0 if all(r["rc"] == 0 for r in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
