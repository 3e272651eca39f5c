#!/bin/sh
# Packs a run directory into one fuzz_rundir input (fuzz/fuzz_rundir.c):
# runs.csv, then each of reps.csv, frames.csv, env.json and shards.csv
# that the directory holds after a line "--- NAME".
#
#   rundir_pack.sh RUN_DIR > INPUT
set -eu
dir=$1
cat "$dir/runs.csv"
for f in reps.csv frames.csv env.json shards.csv; do
    if [ -f "$dir/$f" ]; then
        printf '\n--- %s\n' "$f"
        cat "$dir/$f"
    fi
done
