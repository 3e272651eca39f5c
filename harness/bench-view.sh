#!/usr/bin/env bash
# Is `nprbench view` a slower path to the same pixels? Times one spec in
# `nprbench run` and in the viewer's window, interleaved (run, view, view,
# run, ...), one repetition each time, and compares the two as two runs
# with `nprbench compare --noise 10`: the viewer's frame time against
# run's, with the 95% interval of the ratio. "within-noise" means the
# whole interval lies inside [0.9, 1.1]. The viewer's own costs (the blit
# to the window, the panel, the swap) are outside the timed part, and the
# script prints their medians.
#
#   harness/bench-view.sh [OUT_DIR]
#   SPEC=... ROUNDS=8 FRAMES=200 WARMUP=20 harness/bench-view.sh
#
# Needs a display: under xvfb-run unless DISPLAY is set. Takes about
# ROUNDS * 2 * (FRAMES + WARMUP) frames: about two minutes with the
# defaults on the 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${NPRBENCH:-build/nprbench}
out=${1:-results/runs/bench-view}
spec=${SPEC:-model=bunny:shade=gooch.vertex:camera=static:size=512x512}
rounds=${ROUNDS:-8}
frames=${FRAMES:-200}
warmup=${WARMUP:-20}
size=$(sed -nE 's/.*size=([0-9]+x[0-9]+).*/\1/p' <<<"$spec")
[ -n "$size" ] || { echo "bench-view: give SPEC a size=WxH" >&2; exit 2; }
rm -rf "$out"
mkdir -p "$out/run" "$out/view"
xvfb=()
[ -n "${DISPLAY:-}" ] || xvfb=(xvfb-run -a -s "-screen 0 2048x2048x24")

run_rep() { # repetition r of run
    "$bin" run -b "$spec:frames=$frames:warmup=$warmup:repeat=1:captures=0" \
        --out "$out/run-$1" >"$out/run-$1.log" 2>&1
}
view_rep() { # repetition r of the viewer
    echo "1 state $out/view-$1.state" >"$out/view-$1.script"
    "${xvfb[@]}" "$bin" view --size "$size" --frames $((frames + warmup)) \
        --warmup "$warmup" --times "$out/view-$1.csv" \
        --script "$out/view-$1.script" "$spec" >"$out/view-$1.log" 2>&1
    # The viewer's cell is the part of the window its panel leaves free:
    # only where that is the whole window is it the spec's size.
    local cell
    cell=$(sed -n 's/^cell_size: //p' "$out/view-$1.state")
    [ "$cell" = "$size" ] || {
        echo "bench-view: the viewer drew a ${cell} cell beside its panel," \
            "not $size: give a size narrow enough that the panel leaves" \
            "no room beside it (512x512 does)" >&2
        exit 2
    }
}
for r in $(seq 1 "$rounds"); do
    if [ $((r % 2)) -eq 1 ]; then run_rep "$r"; view_rep "$r"
    else view_rep "$r"; run_rep "$r"; fi
    echo "bench-view: round $r of $rounds done" >&2
done

# The two sides as run directories of one cell, repetition r - 1 each.
full=$(python3 - "$out/run-1/runs.csv" <<'EOF'
import csv, sys
print(next(csv.DictReader(open(sys.argv[1])))['spec'])
EOF
)
for side in run view; do
    printf 'cell,spec,status\n1,"%s",ok\n' "$full" >"$out/$side/runs.csv"
    echo "cell,repetition,frame,ms" >"$out/$side/frames.csv"
done
for r in $(seq 1 "$rounds"); do
    awk -F, -v r=$((r - 1)) 'NR > 1 && $1 == 1 { print "1," r "," $3 "," $4 }' \
        "$out/run-$r/frames.csv" >>"$out/run/frames.csv"
    awk -F, -v r=$((r - 1)) 'NR > 1 { print "1," r "," $1 "," $2 }' \
        "$out/view-$r.csv" >>"$out/view/frames.csv"
done
"$bin" compare "$out/run" "$out/view" --noise 10 --out "$out/compare.csv" |
    tee "$out/compare.txt"
median() { # column $1 of the viewer's times, over every frame
    awk -F, -v c="$1" '$1 != "frame" { print $c }' "$out"/view-*.csv |
        sort -g | awk '{ v[NR] = $1 } END { printf "%.2f", v[int((NR + 1) / 2)] }'
}
echo "view, untimed, median a frame: blit $(median 4) ms, panel $(median 5)" \
    "ms, swap $(median 6) ms"
