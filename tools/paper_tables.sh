#!/usr/bin/env bash
# Reproduces every table recorded in docs/benchmarks.md.
# Usage: bash tools/paper_tables.sh REFERENCE_DIR OUT_DIR
#   REFERENCE_DIR holds ypacarai_grid_100x150.csv and ground_truths.jsonl (inputs only; not shipped)
set -euo pipefail
ref=${1:?usage: paper_tables.sh REFERENCE_DIR OUT_DIR}
out=${2:?usage: paper_tables.sh REFERENCE_DIR OUT_DIR}
exp="$(dirname "$0")/../build/tools/aquafel-experiment"
common=(--map "$ref/ypacarai_grid_100x150.csv" --truths "$ref/ground_truths.jsonl" --quiet)
mkdir -p "$out"
for profile in reference paper improved; do
  for v in 2 4 6 8; do
    "$exp" "${common[@]}" --vehicles "$v" --planner all --profile "$profile" --out "$out/$profile-$v" >/dev/null
  done
  "$exp" "${common[@]}" --vehicles 4 --sweep --profile "$profile" --out "$out/sweep-$profile" >/dev/null
done
"$exp" "${common[@]}" --vehicles 4 --planner aquafel_federated --planner aquafel_centralized \
  --profile reference --repeats 10 --out "$out/reference-4-repeats10" >/dev/null
"$exp" "${common[@]}" --vehicles 4 --planner aquafel_federated --planner aquafel_centralized \
  --profile improved --repeats 10 --out "$out/improved-4-repeats10" >/dev/null
for d in "$out"/*/; do
  echo "### $(basename "$d")"; echo
  cat "$d/table.md" 2>/dev/null || cat "$d/sweep.md"
  echo
done > "$out/all_tables.md"
echo "tables in $out/all_tables.md"
