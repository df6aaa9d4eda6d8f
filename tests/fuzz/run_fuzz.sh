#!/usr/bin/env bash
# One short, reproducible fuzzing session (the ctest fuzz_<target> tests):
#   run_fuzz.sh FUZZER SEED_CORPUS WORKDIR RUNS
# Fuzzes from seed 1 for RUNS inputs (at most 60 s), new inputs into WORKDIR/corpus (emptied
# first) and crashes into WORKDIR/ (never into the source tree); SEED_CORPUS is only read.
set -euo pipefail
fuzzer=$1 seeds=$2 work=$3 runs=$4
rm -rf "$work"
mkdir -p "$work/corpus"
# detect_leaks stays on; the targets touch no system library that leaks
exec "$fuzzer" -seed=1 -runs="$runs" -max_total_time=60 -timeout=10 -rss_limit_mb=2048 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "$seeds"
