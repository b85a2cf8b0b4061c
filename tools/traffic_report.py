#!/usr/bin/env python3
"""Federated vs centralized traffic: runs the scenario pairs with aquafel-run --isolate (root) and
prints a Markdown table of app payload per topic, what crossed the server's link, and bytes on the
wire per host, and the wire's overhead over the delivered payload (issue 10 goal 1: <= 2x).
Usage: tools/traffic_report.py OUT_DIR [VEHICLES ...] [--insecure]   (default 4 8; --insecure runs
the scenarios with the documented opt-out dds: {security: off})"""
import json, os, subprocess, sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
run = os.path.join(root, "build", "tools", "aquafel-run")
args = [a for a in sys.argv[1:] if a != "--insecure"]
insecure = "--insecure" in sys.argv[1:]
out = args[0] if args else "out/traffic"
fleets = [int(v) for v in args[1:]] or [4, 8]
os.makedirs(out, exist_ok=True)


def scenario(name):
    path = os.path.join(root, "scenarios", name + ".yaml")
    if not insecure:
        return path
    text = open(path).read().replace("map: maps/", "map: " + os.path.join(root, "scenarios", "maps") + "/")
    text = text.replace("dds: {", "dds: {security: off, ", 1)
    copy = os.path.join(out, "insecure-" + name + ".yaml")
    open(copy, "w").write(text)
    return copy


reports = {}
for v in fleets:
    for mode in ("federated", "centralized"):
        name = f"ypacarai-{v}asv-{mode}"
        d = os.path.join(out, name)
        subprocess.run([run, scenario(name), "--out", d, "--isolate",
                        "--no-figures"], check=True, stdout=subprocess.DEVNULL)
        reports[(v, mode)] = json.load(open(os.path.join(d, "report.json")))

topics = sorted({t for r in reports.values() for t in r["traffic"]["topics"]})
print("App payload (serialized bytes as written, summed over writers) and messages per topic:\n")
cols = [(v, m) for v in fleets for m in ("federated", "centralized")]
print("| topic | " + " | ".join(f"{v} ASV {m}" for v, m in cols) + " |")
print("|---|" + "---|" * len(cols))
for t in topics:
    cells = []
    for c in cols:
        e = reports[c]["traffic"]["topics"].get(t)
        cells.append(f"{e['bytes']:,} B / {e['messages']}" if e else "—")
    print(f"| {t} | " + " | ".join(cells) + " |")
def total(r):
    return sum(e["bytes"] for e in r["traffic"]["topics"].values()), sum(e["messages"] for e in r["traffic"]["topics"].values())
print("| **total payload** | " + " | ".join(f"{total(reports[c])[0]:,} B / {total(reports[c])[1]}" for c in cols) + " |")
print("| **total delivered** (payload taken by all readers) | " + " | ".join(f"{sum(e['delivered_bytes'] for e in reports[c]['traffic']['topics'].values()):,} B" for c in cols) + " |")
print("| server link in (payload) | " + " | ".join(f"{reports[c]['traffic']['server_link']['in_bytes']:,} B" for c in cols) + " |")
print("| server link out (payload) | " + " | ".join(f"{reports[c]['traffic']['server_link']['out_bytes']:,} B" for c in cols) + " |")
def share(r):
    s = r["traffic"]["server_link"]
    return 100.0 * (s["in_bytes"] + s["out_bytes"]) / max(1, total(r)[0])
print("| server link share of payload | " + " | ".join(f"{share(reports[c]):.0f} %" for c in cols) + " |")
def wire(r):
    i = r["traffic"]["interfaces"]
    return sum(x["tx_bytes"] for x in i.values()), i["h0"]["tx_bytes"] + i["h0"]["rx_bytes"]
print("| wire bytes, all hosts (tx) | " + " | ".join(f"{wire(reports[c])[0]:,} B" for c in cols) + " |")
print("| wire bytes, server host (tx + rx) | " + " | ".join(f"{wire(reports[c])[1]:,} B" for c in cols) + " |")
print("| packets leaving the test network | " + " | ".join(str(reports[c]["traffic"]["leaked_packets"]) for c in cols) + " |")
print("| MSE lake | " + " | ".join(f"{reports[c]['metrics']['mse_lake']:.6f}" for c in cols) + " |")
print("| processes, wall time | " + " | ".join(f"{len(reports[c]['processes'])}, {reports[c]['wall_s']:.2f} s" for c in cols) + " |")
def overhead(r):
    delivered = sum(e["delivered_bytes"] for e in r["traffic"]["topics"].values())
    return wire(r)[0] / max(1, delivered)
print("| wire (all hosts, tx) / delivered payload | " + " | ".join(f"{overhead(reports[c]):.1f}x" for c in cols) + " |")
print("| zone nodes started | " + " | ".join(str(sum(1 for p in reports[c]["processes"] if p["role"] == "node" and p.get("started", True))) for c in cols) + " |")
print("| security | " + " | ".join("off (opt-out)" if insecure else "on" for c in cols) + " |")
