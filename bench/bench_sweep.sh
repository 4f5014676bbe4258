#!/bin/sh
# make bench: the parameter sweep's speed-up on this machine's cores (scripts/sweep.sh, README
# "Sweeps"): the jump sweep of README (11 pushes x 5 core masses, 55 headless runs of 12 s in the
# tube model) with one job, then with one job per core; the two tables must be identical.
#   bench/bench_sweep.sh BIN
set -eu
bin=$1
cores=$(nproc 2>/dev/null || echo 1)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
now() { date +%s.%N; }
run() { scripts/sweep.sh -j "$1" -b "$bin" -o "$tmp/t$1.csv" scripts/sweep_jump.rr \
            p_supply+p_suction=6000:16000:1000 mc=0.5,0.75,1,1.25,1.5; }
t0=$(now); run 1; t1=$(now); run "$cores"; t2=$(now)
cmp -s "$tmp/t1.csv" "$tmp/t$cores.csv" || { echo "bench_sweep: the tables differ between -j 1 and -j $cores" >&2; exit 1; }
awk -v a="$t0" -v b="$t1" -v c="$t2" -v n="$cores" 'BEGIN {
    s1 = b - a; sn = c - b
    printf "sweep: 55 jump runs (12 s simulated each, tube model): -j 1 %.2f s (%.1f runs/s), -j %d %.2f s (%.1f runs/s); speed-up %.2fx on %d cores\n",
           s1, 55 / s1, n, sn, 55 / sn, s1 / sn, n }'
