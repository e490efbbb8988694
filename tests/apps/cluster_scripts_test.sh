#!/usr/bin/env bash
# The Slurm job-array script, run as three array tasks plus its merge step, must reproduce the
# single-run CSV byte for byte.
set -euo pipefail
src=$1 cli=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
export SHIPSTAB=$cli OUT=$work/map
export SWEEP_GRID="--u-min 1 --u-max 8 --n 37 --param a22 --from 0.1 --to 0.5 --n-param 7 --subsystem velocity"
for k in 1 2 3; do
  SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1 bash "$src/bench/cluster/slurm_sweep.sh"
done
bash "$src/bench/cluster/slurm_sweep.sh" merge 3
# shellcheck disable=SC2086
"$cli" sweep $SWEEP_GRID --out single.csv
cmp single.csv map.csv
rows=$(wc -l < map.csv)
[ "$rows" -eq $((37 * 7 + 1)) ] || { echo "expected $((37 * 7 + 1)) lines, got $rows"; exit 1; }
echo "merged shards equal the single run ($rows lines)"
