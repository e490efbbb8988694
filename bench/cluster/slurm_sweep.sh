#!/usr/bin/env bash
# A large stability map as a Slurm job array: each array task computes one shard of the grid,
# then a final step concatenates the shards into one file identical to a single run.
#
#   sbatch --array=1-16 bench/cluster/slurm_sweep.sh          # 16 shards
#   bash bench/cluster/slurm_sweep.sh merge 16                 # afterwards: map.csv
#
# Shards are contiguous blocks of the flattened grid (parameters outer, u0 inner), so the merge
# is a plain concatenation: the first shard with its header, the others without (--no-header).
#SBATCH --job-name=shipstab-map
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
set -euo pipefail
SHIPSTAB=${SHIPSTAB:-build/bin/shipstab}
OUT=${OUT:-map}
# The grid (override with SWEEP_GRID="..."): 2000 speeds x 1000 values of a22/m, 3x3 eigenvalues.
read -ra GRID <<< "${SWEEP_GRID:---u-min 0.5 --u-max 12 --n 2000 --param a22 --from 0.05 --to 0.8 --n-param 1000 --subsystem velocity}"

if [ "${1:-}" = merge ]; then
  n=$2
  cat "$OUT.part1.csv" > "$OUT.csv.tmp"
  for k in $(seq 2 "$n"); do cat "$OUT.part$k.csv" >> "$OUT.csv.tmp"; done
  mv "$OUT.csv.tmp" "$OUT.csv"
  exit 0
fi

k=${SLURM_ARRAY_TASK_ID:?run with sbatch --array=1-N}
n=${SLURM_ARRAY_TASK_COUNT:?run with sbatch --array=1-N}
header=(); [ "$k" -gt 1 ] && header=(--no-header)
"$SHIPSTAB" sweep "${GRID[@]}" --shard "$k/$n" "${header[@]}" --threads "${SLURM_CPUS_PER_TASK:-0}" \
  --out "$OUT.part$k.csv"
