#!/usr/bin/env python3
"""What DDS Security costs: runs each scenario secured (the default, a fresh PKI per run) and with
the opt-out (dds: {security: off}), every process in its own network namespace (aquafel-run
--isolate, root), and prints a Markdown table of wire bytes (all hosts' interfaces), start-up time
(server start -> "mission starts", i.e. participants created, authenticated, matched), PKI
generation, wall time and the lake MSE. Usage:
  sudo python3 tools/security_report.py OUT_DIR [VEHICLES ...]     (default 4 8)"""
import datetime, json, os, re, subprocess, sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
run = os.path.join(root, "build", "tools", "aquafel-run")
out = sys.argv[1] if len(sys.argv) > 1 else "out/security"
fleets = [int(v) for v in sys.argv[2:]] or [4, 8]
os.makedirs(out, exist_ok=True)


def insecure(scenario):
    text = open(scenario).read().replace("map: maps/", "map: " + os.path.join(root, "scenarios", "maps") + "/")
    text = text.replace("dds: {", "dds: {security: off, ", 1)
    path = os.path.join(out, "insecure-" + os.path.basename(scenario))
    open(path, "w").write(text)
    return path


def stamp(line):
    m = re.match(r"\[(\d\d):(\d\d):(\d\d)\.(\d\d\d)\]", line)
    return int(m[1]) * 3600 + int(m[2]) * 60 + int(m[3]) + int(m[4]) / 1000 if m else None


def startup(d):
    lines = open(os.path.join(d, "logs", "server.log")).read().splitlines()
    first = next(stamp(l) for l in lines if stamp(l) is not None)
    start = next(stamp(l) for l in lines if "mission starts" in l)
    return start - first


rows = []
for v in fleets:
    for mode in ("federated", "centralized"):
        name = f"ypacarai-{v}asv-{mode}"
        scen = os.path.join(root, "scenarios", name + ".yaml")
        res = {}
        for sec, path in (("on", scen), ("off", insecure(scen))):
            d = os.path.join(out, f"{name}-{sec}")
            subprocess.run([run, path, "--out", d, "--isolate", "--no-figures"], check=True, stdout=subprocess.DEVNULL)
            r = json.load(open(os.path.join(d, "report.json")))
            wire = sum(c["tx_bytes"] for c in r["traffic"]["interfaces"].values())
            res[sec] = dict(wire=wire, startup=startup(d), wall=r["wall_s"], mse=r["metrics"]["mse_lake"],
                            pki=r.get("security", {}).get("pki_init_s", 0.0))
        rows.append((v, mode, res))

print(f"Measured {datetime.date.today()}, `sudo python3 tools/security_report.py {out} {' '.join(map(str, fleets))}`\n")
print("| fleet | planner | wire bytes off → on | Δ bytes | start-up off → on [s] | PKI init [s] | wall off → on [s] | MSE lake off / on |")
print("|---|---|---|---|---|---|---|---|")
for v, mode, r in rows:
    a, b = r["off"], r["on"]
    print(f"| {v} ASV | {mode} | {a['wire']:,} → {b['wire']:,} | {100.0 * (b['wire'] - a['wire']) / a['wire']:+.1f} % | "
          f"{a['startup']:.2f} → {b['startup']:.2f} | {b['pki']:.2f} | {a['wall']:.2f} → {b['wall']:.2f} | "
          f"{a['mse']:.6g} / {b['mse']:.6g} |")
