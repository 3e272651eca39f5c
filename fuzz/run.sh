#!/bin/sh
# Runs one libFuzzer target for a bounded time on a fresh copy of its seed
# corpus, so the run never writes into the source tree; crash, leak and
# timeout inputs land in the work directory (see fuzz/README.md).
#
#   run.sh BINARY SEEDS WORKDIR SECONDS [libFuzzer flags...]
set -eu
bin=$1 seeds=$2 work=$3 secs=$4
shift 4
rm -rf "$work/corpus"
mkdir -p "$work/corpus" "$work/artifacts"
cp "$seeds"/* "$work/corpus/"
# -rss_limit_mb bounds the whole process; -malloc_limit_mb (defaulting to
# it) one allocation. Under ASan the address-space cap around imports
# (model.c) cannot bite, as ASan's shadow already maps terabytes; these are
# what stop an input that makes assimp allocate gigabytes.
export LSAN_OPTIONS="suppressions=$(dirname "$0")/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
exec "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$@" \
    "$work/corpus"
