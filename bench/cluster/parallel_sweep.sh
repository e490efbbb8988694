#!/usr/bin/env bash
# The same map on one workstation or over ssh hosts with GNU parallel, N shards, then merged:
#
#   bash bench/cluster/parallel_sweep.sh 8            # -> map.csv, identical to a single run
#   PARALLEL_HOSTS="-S host1,host2" bash bench/cluster/parallel_sweep.sh 32
set -euo pipefail
n=${1:-8}
SHIPSTAB=${SHIPSTAB:-build/bin/shipstab}
OUT=${OUT:-map}
GRID=${SWEEP_GRID:-"--u-min 0.5 --u-max 12 --n 2000 --param a22 --from 0.05 --to 0.8 --n-param 1000 --subsystem velocity"}
# shellcheck disable=SC2086
seq 1 "$n" | parallel ${PARALLEL_HOSTS:-} --halt now,fail=1 \
  "$SHIPSTAB sweep $GRID --shard {}/$n --threads 1 \$( [ {} -gt 1 ] && echo --no-header ) --out $OUT.part{}.csv"
: > "$OUT.csv.tmp"
for k in $(seq 1 "$n"); do cat "$OUT.part$k.csv" >> "$OUT.csv.tmp"; done
mv "$OUT.csv.tmp" "$OUT.csv"
