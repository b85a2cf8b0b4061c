#!/usr/bin/env python3
"""The federated/centralized traffic trade-off (issue 10): runs the matrix

    fleet {4, 8, 16} x sample payload {1 value, 5 parameters, 1 KB} x exploitation {10, 20 km}
    x mode {federated, centralized}

with aquafel-run --isolate (root: every process in its own network namespace, the bridge's
counters give the bytes on the wire), in lock-step (zone nodes with the plan, the default) on
the Ypacarai map after a 10 km exploration, and writes DIR/study.csv, DIR/study.md and, with aquafel_study_plot (tests/bench), DIR/study.png.

At the server link it records the payload (serialized bytes the server's readers took plus what
its writers sent: the runner's server_link) and the wire (the server host's interface, tx + rx:
every RTPS, discovery and security byte). The payloads beyond one value are synthetic
(`sensor: {payload_bytes: N}`: N bytes of further sensor data on every sample, which no learner
reads): 5 parameters = 4 more doubles (32 B), 1 KB = a spectrum-sized record (1016 B more).
There are no faults in these runs, so the lease is 30 s (heartbeats stay at 0.5 s): a 16-ASV
secured start-up of 33 processes on two cores must not be taken for lost peers.

Usage: sudo tools/tradeoff_study.py DIR [--fleets 4,8,16] [--payloads 0,32,1016]
       [--lengths 10,20] [--modes federated,centralized] [--insecure] [--resume]
(--resume keeps the runs DIR already has; a run that fails is recorded as failed, not retried.)"""
import argparse, csv, json, os, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# $AQUAFEL_RUN: another aquafel-run (with AQUAFEL_BIN_DIR for its roles), e.g. a copy that a
# rebuild during the study does not replace.
RUN = os.environ.get("AQUAFEL_RUN", os.path.join(ROOT, "build", "tools", "aquafel-run"))
PLOT = os.path.join(ROOT, "build", "tests", "bench", "aquafel_study_plot")
PAYLOAD_NAMES = {0: "1 value", 32: "5 parameters", 1016: "1 KB"}
FIELDS = ["fleet", "payload_bytes", "payload", "exploitation_km", "mode", "ok", "wall_s", "samples", "mse_lake",
          "peers_lost",
          "server_payload_in", "server_payload_out", "server_wire_tx", "server_wire_rx", "all_wire_tx",
          "delivered_payload"]


def ints(text):
    return [int(x) for x in text.split(",") if x]


def scenario(d, fleet, payload, km, mode, insecure):
    text = f"""# tools/tradeoff_study.py: {fleet} ASVs, {mode}, {km} km of exploitation, {payload} B of sensor payload
name: study-{fleet}-{mode}-{km}km-{payload}B
map: {os.path.join(ROOT, "scenarios", "maps", "ypacarai.geojson")}
cell_size_m: 100
vehicles: {fleet}
planner: aquafel_{mode}
profile: reference
distances_km: {{exploration: 10, total: {10 + km}}}
truth:
  generate: {{seed: 1000001}}
seed: 1
clock: {{mode: lockstep}}
dds: {{domain: 96, transport: localhost{", security: off" if insecure else ""}}}
sensor: {{range: [0, 1], payload_bytes: {payload}}}
protocol: {{heartbeat_s: 0.5, lease_s: 30}}  # no faults here: 33 secured processes start on two cores
topology: {{nodes: at-plan}}
"""
    path = os.path.join(d, "scenario.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def measure(d, fleet, payload, km, mode, insecure):
    os.makedirs(d, exist_ok=True)
    row = {"fleet": fleet, "payload_bytes": payload, "payload": PAYLOAD_NAMES.get(payload, f"{payload} B more"),
           "exploitation_km": km, "mode": mode, "ok": 0}
    timeout = 120 + 30 * fleet  # a 16-ASV secured start-up is the slow part
    cmd = [RUN, scenario(d, fleet, payload, km, mode, insecure), "--out", os.path.join(d, "run"), "--isolate",
           "--no-figures", "--timeout", str(timeout)]
    with open(os.path.join(d, "run.log"), "w") as log:
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, timeout=timeout + 120).returncode
    path = os.path.join(d, "run", "report.json")
    if rc != 0 or not os.path.exists(path):
        print(f"  failed (rc {rc}): see {d}/run.log", file=sys.stderr)
        return row
    r = json.load(open(path))
    t = r["traffic"]
    server = next(h for h in t["interfaces"].values() if h["role"] == "server")
    # A peer declared lost (a starved machine) changes the mission: such a run is flagged.
    lost = sum(1 for e in r.get("events", []) if e["what"] in ("lost", "never joined"))
    row.update(ok=1, wall_s=round(r["wall_s"], 2), samples=r["samples"], mse_lake=r["metrics"]["mse_lake"],
               peers_lost=lost,
               server_payload_in=t["server_link"]["in_bytes"], server_payload_out=t["server_link"]["out_bytes"],
               server_wire_tx=server["tx_bytes"], server_wire_rx=server["rx_bytes"],
               all_wire_tx=sum(h["tx_bytes"] for h in t["interfaces"].values()),
               delivered_payload=sum(e["delivered_bytes"] for e in t["topics"].values()))
    return row


def kb(x):
    return f"{x / 1000:,.0f}"


def table(rows):
    """Markdown: one line per (fleet, payload, length); federated / centralized side by side."""
    by = {(r["fleet"], r["payload_bytes"], r["exploitation_km"], r["mode"]): r for r in rows}
    out = ["| fleet | sample payload | exploitation | server link payload, fed / cent [KB] | "
           "server host wire, fed / cent [KB] | fed / cent, payload | fed / cent, wire | samples |",
           "|---|---|---|---|---|---|---|---|"]
    for (fleet, payload, km) in sorted({k[:3] for k in by}):
        f, c = by.get((fleet, payload, km, "federated")), by.get((fleet, payload, km, "centralized"))
        if not (f and c and f["ok"] and c["ok"]):
            out.append(f"| {fleet} | {PAYLOAD_NAMES.get(payload, payload)} | {km} km | failed | | | | |")
            continue
        fp = f["server_payload_in"] + f["server_payload_out"]
        cp = c["server_payload_in"] + c["server_payload_out"]
        fw = f["server_wire_tx"] + f["server_wire_rx"]
        cw = c["server_wire_tx"] + c["server_wire_rx"]
        mark = lambda a, b: f"**{a / b:.2f}**" if a < b else f"{a / b:.2f}"
        flag = " (peers lost: %d / %d)" % (f["peers_lost"], c["peers_lost"]) if f["peers_lost"] or c["peers_lost"] else ""
        out.append(f"| {fleet} | {PAYLOAD_NAMES.get(payload, payload)} | {km} km | {kb(fp)} / {kb(cp)} | "
                   f"{kb(fw)} / {kb(cw)} | {mark(fp, cp)} | {mark(fw, cw)} | {f['samples']} / {c['samples']}{flag} |")
    return "\n".join(out)


def crossovers(rows):
    """Markdown: per fleet and payload, the exploitation length at which federated starts to cost
    the server less than centralized, extrapolated linearly from the measured lengths (each
    mode's fixed cost plus its cost per km of exploitation)."""
    by = {(r["fleet"], r["payload_bytes"], r["exploitation_km"], r["mode"]): r for r in rows if r["ok"]}
    out = ["| fleet | sample payload | per km of exploitation, fed / cent [KB] (payload) | payload crossover | "
           "per km, fed / cent [KB] (wire) | wire crossover |", "|---|---|---|---|---|---|"]
    for (fleet, payload) in sorted({k[:2] for k in by}):
        kms = sorted({k[2] for k in by if k[:2] == (fleet, payload)})
        if len(kms) < 2:
            continue
        a, b = kms[0], kms[-1]
        try:
            f = [by[(fleet, payload, km, "federated")] for km in (a, b)]
            c = [by[(fleet, payload, km, "centralized")] for km in (a, b)]
        except KeyError:
            continue
        cells = []
        for pick in (lambda r: r["server_payload_in"] + r["server_payload_out"],
                     lambda r: r["server_wire_tx"] + r["server_wire_rx"]):
            fa, fb, ca, cb = pick(f[0]), pick(f[1]), pick(c[0]), pick(c[1])
            fs, cs = (fb - fa) / (b - a), (cb - ca) / (b - a)
            if fa <= ca:
                at = f"below {a} km"
            elif cs > fs:
                at = f"{a + (fa - ca) / (cs - fs):.0f} km"
            else:
                at = "none (federated grows as fast)"
            cells += [f"{fs / 1000:.1f} / {cs / 1000:.1f}", at]
        out.append(f"| {fleet} | {PAYLOAD_NAMES.get(payload, payload)} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--fleets", default="4,8,16")
    ap.add_argument("--payloads", default="0,32,1016")
    ap.add_argument("--lengths", default="10,20")
    ap.add_argument("--modes", default="federated,centralized")
    ap.add_argument("--insecure", action="store_true", help="dds: {security: off} (the documented opt-out)")
    ap.add_argument("--resume", action="store_true", help="keep the runs already in OUT")
    a = ap.parse_args()
    if os.geteuid() != 0:
        sys.exit("tradeoff_study.py: needs root (aquafel-run --isolate makes network namespaces)")
    for p in ints(a.payloads):
        if not 0 <= p <= 4096:
            sys.exit(f"tradeoff_study.py: payload {p} B: must be in 0..4096")
    os.makedirs(a.out, exist_ok=True)
    rows = []
    matrix = [(f, p, km, m) for f in ints(a.fleets) for p in ints(a.payloads) for km in ints(a.lengths)
              for m in a.modes.split(",")]
    t0 = time.time()
    for i, (fleet, payload, km, mode) in enumerate(matrix):
        d = os.path.join(a.out, f"{fleet}asv-{mode}-{km}km-{payload}B")
        done = os.path.join(d, "row.json")
        if a.resume and os.path.exists(done):
            rows.append(json.load(open(done)))
            continue
        print(f"[{i + 1}/{len(matrix)}, {time.time() - t0:.0f} s] {fleet} ASVs {mode}, {km} km, {payload} B",
              file=sys.stderr)
        row = measure(d, fleet, payload, km, mode, a.insecure)
        json.dump(row, open(done, "w"))
        rows.append(row)
    with open(os.path.join(a.out, "study.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    md = table(rows) + "\n\n" + crossovers(rows)
    open(os.path.join(a.out, "study.md"), "w").write(md + "\n")
    print(md)
    if os.path.exists(PLOT):
        subprocess.run([PLOT, os.path.join(a.out, "study.csv"), os.path.join(a.out, "study.png")], check=True)
        print(f"\nplot: {os.path.join(a.out, 'study.png')}")


if __name__ == "__main__":
    main()
