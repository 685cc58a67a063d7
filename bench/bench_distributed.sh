#!/usr/bin/env bash
# Measured distributed pave: the motor-rig gains (k1, k2) at the CLI's default tolerance, one thread
# per rank, as one plain process, then under mpirun with 1 and 2 ranks. Prints the wall time of each,
# the parallel efficiency at 2 ranks (t / (2 t2)) and rank 0's per-rank load line (boxes decided and
# busy seconds per rank: the load imbalance). Usage: bench/bench_distributed.sh [build dir]
set -euo pipefail
sliver="${1:-build}/app/sliver"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
args=(pave builtin:motor-rig-gains --over k1,k2 --threads 1 --json)
wall() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null 2> "$log"; t1=$(date +%s.%N); awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }'; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
t0=$(wall "$sliver" "${args[@]}" --quiet)
t1=$(wall mpirun -n 1 "$sliver" "${args[@]}")
t2=$(wall mpirun -n 2 "$sliver" "${args[@]}")
load=$(grep "ranks, boxes per rank" "$log" || true)
printf 'plain process: %.2f s\nmpirun -n 1:   %.2f s\nmpirun -n 2:   %.2f s\n' "$t0" "$t1" "$t2"
eff() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a / (2 * b) }'; }
printf 'efficiency at 2 ranks: %s (against the plain process), %s (against mpirun -n 1)\n%s\n' \
  "$(eff "$t0" "$t2")" "$(eff "$t1" "$t2")" "$load"
