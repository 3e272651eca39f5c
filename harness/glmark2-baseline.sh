#!/usr/bin/env bash
# glmark2-baseline.sh -- gooch.vertex against glmark2, alternated pair by pair.
#
# Compares
#     nprbench run -b model=bunny:shade=gooch.vertex:size=512x512:frames=300 \
#         --backend egl-surfaceless
# with glmark2's Gouraud shading of the same bunny, on the same machine.
# glmark2 here draws the Stanford bunny (69,666 triangles) at 512x512 with
# Mesa's llvmpipe (CPU rasteriser) into an off-screen FBO under Xvfb,
# ending every frame with glFinish().  The model spins about Y at 36 deg/s
# with back faces culled, as nprbench's orbit does.
#
# A shared VM drifts by 20-30% from minute to minute, so the two programs
# run in PAIRS, one after the other, the order swapped every pair
# (glmark2 first in odd pairs, nprbench first in even ones), and the
# ratio is taken pair by pair: drift that lasts a pair lands on both.
#
# Usage: harness/glmark2-baseline.sh [--pairs N] [--nprbench BIN]
#            [--spec NPRBENCH_SPEC] [--lp-threads N] [GLMARK2_SPEC]
#   --pairs N    pairs to run (default 6; at least 1).  From 6 pairs on,
#                the ratio gets a 95% interval (the exact Wilcoxon
#                signed-rank interval of the pairs' log ratios, about
#                their Hodges-Lehmann median); below 6 only the pairs'
#                spread (min-max), since no interval reaches 95%.
#   --nprbench BIN   the nprbench binary (default build/nprbench)
#   --spec SPEC  nprbench's spec (default the line above:
#                model=bunny:shade=gooch.vertex:size=512x512:frames=300)
#   --lp-threads N  run nprbench with LP_NUM_THREADS=N (llvmpipe's
#                rasterizer threads; its default is one per CPU). glmark2
#                keeps llvmpipe's default, which is its fastest on the
#                2-core VM (docs/glmark2.md). nprbench's env.json records it.
#   --pairs 0    glmark2 alone, as a baseline fps (no nprbench).
#   GLMARK2_SPEC a glmark2 benchmark spec, default
#                shading:shading=gouraud:model=bunny (e.g.
#                shading:shading=cel:model=bunny against shade=cel.texture).
#                Each glmark2 run lasts glmark2's default 10 s.
# Output: each program's output as it runs, then one line per pair:
#   pair <i> glmark2 fps=<G> nprbench fps=<N> ratio=<N/G>
# and a last line:
#   ratio nprbench/glmark2 median=<R> [<lo>, <hi>] (95%, N pairs)
# or with fewer than 6 pairs: ... median=<R> spread <min>-<max> (N pairs)
# Installs glmark2-x11 and xvfb (Debian) if they are missing.
set -euo pipefail

die() { echo "glmark2-baseline: $*" >&2; exit 1; }

pairs=6
npr_bin=build/nprbench
npr_spec="model=bunny:shade=gooch.vertex:size=512x512:frames=300"
lp_threads=
specs=()
while [ $# -gt 0 ]; do
    case "$1" in
        --pairs) [ $# -ge 2 ] || die "--pairs needs a number"
                 pairs=$2; shift 2 ;;
        --nprbench) [ $# -ge 2 ] || die "--nprbench needs a path"
                    npr_bin=$2; shift 2 ;;
        --spec) [ $# -ge 2 ] || die "--spec needs a spec"
                npr_spec=$2; shift 2 ;;
        --lp-threads) [ $# -ge 2 ] || die "--lp-threads needs a number"
                      lp_threads=$2; shift 2 ;;
        -*) die "unknown option '$1' (see the comment at the top)" ;;
        *) specs+=("$1"); shift ;;
    esac
done
[[ "$pairs" =~ ^[0-9]+$ ]] || die "--pairs '$pairs' is not a number"
[ -z "$lp_threads" ] || [[ "$lp_threads" =~ ^[1-9][0-9]*$ ]] ||
    die "--lp-threads '$lp_threads' is not a positive number"
[ ${#specs[@]} -gt 0 ] || specs=("shading:shading=gouraud:model=bunny")
[ "$pairs" -eq 0 ] || [ ${#specs[@]} -eq 1 ] ||
    die "pairs compare one glmark2 spec, not ${#specs[@]}"
[ "$pairs" -eq 0 ] || [ -x "$npr_bin" ] ||
    die "no nprbench at '$npr_bin' (build it, or give --nprbench BIN)"

# --- install what is missing ------------------------------------------------
pkg_installed() {
    dpkg -s "$1" 2>/dev/null | grep -q '^Status: install ok installed'
}
missing=()
for p in glmark2-x11 xvfb; do
    pkg_installed "$p" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" -eq 0 ]; then
        SUDO=()
    else
        command -v sudo >/dev/null 2>&1 ||
            die "need root or sudo to install: ${missing[*]}"
        SUDO=(sudo)
    fi
    apt_install() {
        "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive \
            apt-get install -y "${missing[@]}"
    }
    echo "glmark2-baseline: installing ${missing[*]}" >&2
    if ! apt_install; then
        "${SUDO[@]}" apt-get update || die "apt-get update failed"
        apt_install || die "could not install ${missing[*]}"
    fi
fi
command -v glmark2 >/dev/null 2>&1 || die "glmark2 not found after install"
command -v xvfb-run >/dev/null 2>&1 || die "xvfb-run not found after install"

# --- check the specs ---------------------------------------------------------
# glmark2 runs its whole default suite for an unknown scene name, and only
# warns (then uses the default) for an unknown option or value: catch both.
mapfile -t scenes < <(glmark2 -l 2>/dev/null | sed -n 's/^\[Scene\] *//p')
[ ${#scenes[@]} -gt 0 ] || die "'glmark2 -l' listed no scenes"
bench_args=()
for s in "${specs[@]}"; do
    scene=${s%%:*}
    grep -qxF -- "$scene" <<<"$(printf '%s\n' "${scenes[@]}")" ||
        die "unknown glmark2 scene '$scene' in spec '$s' (see: glmark2 -l)"
    bench_args+=(-b "$s")
done

# --- run ---------------------------------------------------------------------

log=$(mktemp "${TMPDIR:-/tmp}/glmark2-baseline.XXXXXX")
npr_out=$(mktemp -d "${TMPDIR:-/tmp}/glmark2-baseline-npr.XXXXXX")
trap 'rm -rf "$log" "$npr_out"' EXIT

# Runs glmark2 once over bench_args; sets glmark2_fps to its fps per spec.
run_glmark2() {
    # Force Mesa's software rasteriser (Xvfb has no DRI, but be explicit).
    local rc=0
    LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe \
    xvfb-run -a -s '-screen 0 1024x768x24' \
        glmark2 --off-screen -s 512x512 --frame-end finish "${bench_args[@]}" \
        2>&1 | tee "$log" || rc=$?
    [ "$rc" -eq 0 ] || die "glmark2 (under xvfb-run) failed with exit status $rc"

    # Strip any terminal colour codes before parsing.
    local clean
    clean=$(sed 's/\x1b\[[0-9;]*m//g' "$log")

    if grep -q "^Warning: Scene .* doesn't accept" <<<"$clean"; then
        die "glmark2 rejected an option or value (see 'Warning:' above); spec(s): ${specs[*]}"
    fi

    local renderer
    renderer=$(printf '%s\n' "$clean" | sed -n 's/^ *GL_RENDERER: *//p' | head -n1)
    [ -n "$renderer" ] || die "glmark2 printed no GL_RENDERER"
    case "$renderer" in
        *llvmpipe*) ;;
        *) die "renderer is '$renderer', not llvmpipe; the baseline would be meaningless" ;;
    esac

    # glmark2 prints one result line per benchmark, in order:
    #   [scene] opts: FPS: 145 FrameTime: 6.932 ms
    # (or "... Unsupported" / "... Set up failed" when it could not run).
    local results
    mapfile -t results < <(printf '%s\n' "$clean" | grep -E '^\[[^]]+\] ')
    [ ${#results[@]} -eq ${#specs[@]} ] ||
        die "expected ${#specs[@]} result line(s) from glmark2, got ${#results[@]}"

    glmark2_fps=()
    local i fps
    for i in "${!specs[@]}"; do
        fps=$(printf '%s\n' "${results[$i]}" | sed -n 's/.*FPS: *\([0-9][0-9.]*\).*/\1/p')
        [ -n "$fps" ] || die "no FPS for '${specs[$i]}': ${results[$i]}"
        glmark2_fps+=("$fps")
    done
}

# Runs nprbench's spec once (its own run directory each time); sets
# npr_fps to runs.csv's fps (the median of the cell's repetitions).
run_nprbench() {
    local dir="$npr_out/run-$1"
    local env_args=()
    [ -z "$lp_threads" ] || env_args=("LP_NUM_THREADS=$lp_threads")
    env "${env_args[@]}" "$npr_bin" run --backend egl-surfaceless \
        --out "$dir" -b "$npr_spec" ||
        die "nprbench run failed (spec $npr_spec)"
    npr_fps=$(python3 - "$dir/runs.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
if len(rows) != 1 or rows[0].get("status") != "ok":
    sys.exit("runs.csv: want one ok row, got %d" % len(rows))
print(rows[0]["fps"])
PY
) || die "no fps in $dir/runs.csv"
}

if [ "$pairs" -eq 0 ]; then
    run_glmark2
    for i in "${!specs[@]}"; do
        echo "glmark2 ${specs[$i]} fps=${glmark2_fps[$i]}"
    done
    exit 0
fi

lines=()
ratios=()
for ((p = 1; p <= pairs; p++)); do
    if ((p % 2 == 1)); then
        run_glmark2; run_nprbench "$p"
    else
        run_nprbench "$p"; run_glmark2
    fi
    r=$(awk -v n="$npr_fps" -v g="${glmark2_fps[0]}" 'BEGIN { printf "%.4f", n / g }')
    ratios+=("$r")
    lines+=("pair $p glmark2 fps=${glmark2_fps[0]} nprbench fps=$npr_fps ratio=$r")
done
printf '%s\n' "${lines[@]}"
# The median ratio and, from 6 pairs on, the exact Wilcoxon signed-rank
# 95% interval: order statistics of the Walsh averages of the log ratios.
python3 - "${ratios[@]}" <<'PY'
import math, statistics, sys
r = [float(x) for x in sys.argv[1:]]
n = len(r)
x = [math.log(v) for v in r]
walsh = sorted((x[i] + x[j]) / 2 for i in range(n) for j in range(i, n))
med = math.exp(statistics.median(walsh))
# Exact null distribution of the signed-rank statistic T+ (0..n(n+1)/2).
m = n * (n + 1) // 2
counts = [1] + [0] * m
for k in range(1, n + 1):
    for t in range(m, k - 1, -1):
        counts[t] += counts[t - k]
total = 2 ** n
c, tail = 0, 0
while tail + counts[c] <= 0.025 * total:
    tail += counts[c]
    c += 1
if c == 0:
    print("ratio nprbench/glmark2 median=%.3f spread %.3f-%.3f (%d pairs; "
          "fewer than 6 give no 95%% interval)" % (med, min(r), max(r), n))
else:
    lo, hi = math.exp(walsh[c - 1]), math.exp(walsh[len(walsh) - c])
    print("ratio nprbench/glmark2 median=%.3f [%.3f, %.3f] (95%%, %d pairs)"
          % (med, lo, hi, n))
PY
