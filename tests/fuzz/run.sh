#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a total time budget (builds nothing).
#   bash tests/fuzz/run.sh [BUILD_DIR=build-fuzz] [TOTAL_SECONDS=60]
# Each target gets an equal share of the budget (-max_total_time), -timeout=5 per input, on a
# fresh copy of its seed corpus: tests/fuzz/corpus/<target>/ plus, for the loader,
# data/vessels/*.toml, data/scenarios/*.toml and tests/data/bad/*.toml. Findings (crash-*,
# timeout-*, leak-*, oom-*) are kept in BUILD_DIR/fuzz/findings/<target>/. Exit status: 0 when
# no target found anything, 1 on any finding, 2 on a usage error (missing build or target).
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-build-fuzz}"
budget="${2:-60}"
case "$build" in /*) ;; *) build="$root/$build" ;; esac
if ! [[ "$budget" =~ ^[0-9]+$ ]] || (( budget < 1 )); then
  echo "run.sh: TOTAL_SECONDS must be a positive integer, got '$budget'" >&2
  exit 2
fi
targets=(fuzz_vessel_loader fuzz_set_override)
share=$(( budget / ${#targets[@]} ))
(( share < 1 )) && share=1
status=0
for t in "${targets[@]}"; do
  bin="$build/fuzz/$t"
  if [[ ! -x "$bin" ]]; then
    echo "run.sh: $bin not found: build with 'cmake --preset fuzz && cmake --build --preset fuzz'" >&2
    exit 2
  fi
  work="$build/fuzz/work/$t"
  findings="$build/fuzz/findings/$t"
  rm -rf "$work" "$findings"
  mkdir -p "$work" "$findings"
  cp "$here/corpus/$t"/* "$work"/ 2>/dev/null || true
  if [[ "$t" == fuzz_vessel_loader ]]; then
    for f in "$root"/data/vessels/*.toml "$root"/data/scenarios/*.toml "$root"/tests/data/bad/*.toml; do
      [[ -f "$f" ]] && cp "$f" "$work/$(basename "$(dirname "$f")")_$(basename "$f")"
    done
  fi
  echo "== $t: ${share}s on $(ls "$work" | wc -l) seeds"
  log="$build/fuzz/$t.log"
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
    "$bin" -max_total_time="$share" -timeout=5 -rss_limit_mb=2048 -max_len=8192 \
           -artifact_prefix="$findings/" -print_final_stats=1 "$work" >"$log" 2>&1
  rc=$?
  tail -n 15 "$log" | grep -E "stat::number_of_executed_units|stat::peak_rss_mb|Done|FINDING|ERROR|SUMMARY" || true
  if (( rc != 0 )) || compgen -G "$findings/*" >/dev/null; then
    echo "run.sh: $t: FINDING (exit $rc); see $log and $findings/" >&2
    grep -m3 -E "FUZZ FINDING|ERROR: |runtime error" "$log" >&2 || true
    status=1
  fi
done
exit $status
