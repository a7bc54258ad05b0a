#!/usr/bin/env bash
# Whole-process figures of sweeps (docs/scaling.md "Measured"): a 16-run sweep of the default
# scenario (seeds 1..16) on one core (`--jobs 1` held to CPU 0, since building a run also uses a
# second core where there is one) and on two worker threads, best of REPEATS, and the per-run cost
# next to `trackride run --check` (reading and building one run's scenario, no stepping).
# Usage: scripts/bench-sweep.sh [REPEATS]   (after cargo build --release -p trackride)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/trackride
repeats=${1:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp examples/default.toml "$work/base.toml"
cat > "$work/spec.toml" <<'SPEC'
scenario = "base.toml"
[grid]
seed = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
SPEC

best() { # best wall time (s) of $repeats runs of the command
  local best=
  for _ in $(seq "$repeats"); do
    local t
    t=$(/usr/bin/time -f "%e" "$@" 2>&1 >/dev/null | tail -n 1)
    if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN{exit !(a<b)}'; then best=$t; fi
  done
  echo "$best"
}

one=$(best taskset -c 0 "$bin" sweep "$work/spec.toml" --out "$work/o1" --jobs 1 --quiet)
two=$(best "$bin" sweep "$work/spec.toml" --out "$work/o2" --jobs 2 --quiet)
check=$(best "$bin" run "$work/base.toml" --check)
cmp "$work/o1/results.csv" "$work/o2/results.csv" && echo "results.csv: --jobs 1 and --jobs 2 equal"
awk -v one="$one" -v two="$two" -v check="$check" 'BEGIN {
  printf "16 runs of the default scenario (60 s simulated each)\n"
  printf "  --jobs 1, one core: %.2f s (%.3f s a run, %.0fx real time)\n", one, one / 16, 16 * 60 / one
  printf "  --jobs 2: %.2f s (%.3f s a run, %.0fx real time)\n", two, two / 16, 16 * 60 / two
  printf "  speed-up on 2 cores: %.2fx\n", one / two
  printf "  run --check (read, check and build one run): %.3f s\n", check
}'
