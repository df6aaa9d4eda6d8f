#!/usr/bin/env bash
# One short, reproducible fuzzing session (the ctest fuzz_<target> tests):
#   run_fuzz.sh FUZZER SEED_CORPUS WORKDIR RUNS [MAX_LEN]
# Fuzzes from seed 1 for RUNS inputs (at most 60 s) of at most MAX_LEN bytes (8192), new
# inputs into WORKDIR/corpus (emptied first) and crashes into WORKDIR/ (never into the
# source tree); SEED_CORPUS is only read.
set -euo pipefail
fuzzer=$1 seeds=$2 work=$3 runs=$4 max_len=${5:-8192}
rm -rf "$work"
mkdir -p "$work/corpus"
exec "$fuzzer" -seed=1 -runs="$runs" -max_total_time=60 -timeout=10 -rss_limit_mb=2048 \
    -max_len="$max_len" -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "$seeds"
