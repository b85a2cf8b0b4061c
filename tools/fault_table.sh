#!/usr/bin/env bash
# Runs every fault scenario of scenarios/faults (and the clean runs they compare with) and prints
# the fault table of docs/benchmarks.md. Needs root for the --isolate cases (nftables loss and
# partitions inside the runner's namespaces). Usage: sudo bash tools/fault_table.sh OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: fault_table.sh OUT_DIR}
mkdir -p "$out"
run() {  # name scenario extra...
  local name=$1 scen=$2; shift 2
  rm -rf "$out/$name"
  ./build/tools/aquafel-run "$scen" --out "$out/$name" --no-figures "$@" > "$out/$name.log" 2>&1 || true
}
run clean-lockstep scenarios/ypacarai-4asv-federated.yaml --domain 91
run clean-lockstep-isolated scenarios/ypacarai-4asv-federated.yaml --domain 92 --isolate
run clean-realtime scenarios/ypacarai-4asv-realtime.yaml --domain 93
for f in scenarios/faults/*.yaml; do
  n=$(basename "$f" .yaml); iso=""
  case $n in *loss*|*partition*) iso=--isolate ;; esac
  run "$n" "$f" $iso
  # The partition scenarios are shorter (3 + 3 km at 50x): their own clean twin.
  case $n in *partition*) run "clean-$n" "$f" --no-faults ;; esac
done
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
def load(n):
    try: return json.load(open(os.path.join(out, n, "report.json")))
    except Exception: return None
clean = {"lockstep": load("clean-lockstep"), "lockstep-isolated": load("clean-lockstep-isolated"),
         "realtime": load("clean-realtime")}
print("| fault scenario | fault | detected after [s] | recovered after [s] | taken / accepted / rejected / duplicates / lost | MSE lake (clean) | peak error (clean) | wall [s] (clean) | exit |")
print("|---|---|---|---|---|---|---|---|---|")
for n in sorted(os.listdir(out)):
    if n.startswith("clean") or not os.path.isdir(os.path.join(out, n)): continue
    r = load(n)
    if r is None:
        print(f"| {n} | | | | | | | | no report |"); continue
    base = load("clean-" + n) or clean["realtime" if n.startswith("realtime") else ("lockstep-isolated" if "loss" in n else "lockstep")]
    f = (r.get("faults") or [{}])[0]
    d = r.get("delivery", {})
    fmt = lambda v: "-" if v is None else f"{v:.2f}"
    m = r.get("metrics", {}); bm = base.get("metrics", {}) if base else {}
    ok = all(p["exit_code"] == 0 or p.get("restarts", 0) == 0 and p["exit_code"] == 137 for p in r["processes"])
    print(f"| {n} | `{f.get('spec','')}` | {fmt(f.get('detected_after_s'))} | {fmt(f.get('recovered_after_s'))} | "
          f"{d.get('taken')} / {d.get('accepted')} / {d.get('rejected')} / {d.get('duplicates')} / {d.get('lost')} | "
          f"{m.get('mse_lake', float('nan')):.6f} ({bm.get('mse_lake', float('nan')):.6f}) | "
          f"{m.get('peak_error', float('nan')):.4f} ({bm.get('peak_error', float('nan')):.4f}) | "
          f"{r['wall_s']:.1f} ({base['wall_s'] if base else float('nan'):.1f}) | {'ok' if ok and 'metrics' in r else 'FAILED'} |")
PY
