#!/usr/bin/env bash
# Checks that a restructuring changed no behaviour: runs the ten named
# suites, cut down to frames=2, warmup=0 and repeat=1 (captures do not
# depend on them), with two builds, and compares them cell by cell.
#
#   harness/same-rows.sh BASE_BINARY NEW_BINARY OUT_DIR [SUITE...]
#
# Every runs.csv column must be equal except those derived from a clock
# (the fps, frame-time and *_ms columns, pareto which is derived from fps,
# reps-level timing) and model_source (file or cache, which depends on the
# cache's state: each side gets a fresh NPR_CACHE_DIR anyway), and in
# `built` the crease sets a newer build records and the base did not.
# Every saved frame (frames/cell-NNN/*) must be byte for byte the same.
# Prints one line a suite and exits 0 when all are the same, 1 otherwise.
#
# A base that names the line scores sil_precision, sil_recall and
# sil_scoring compares them with the new build's line_precision,
# line_recall and line_scoring (`renamed` below); the new build's line_f1
# and line_tol_px, which such a base lacks, must then be what the base's
# figures give: 2PR/(P+R) of its precision and recall to within the
# columns' rounding (empty where P + R is 0), and a tolerance of 1 where it
# scored on pixels (empty on edges).
#
# KEEP=base keeps base run directories already in OUT_DIR (run the base
# once, check new builds against it). A base binary from an earlier
# revision: `git worktree add /tmp/base REV
# && cmake -S /tmp/base -B /tmp/base/build -DCMAKE_BUILD_TYPE=Release &&
# cmake --build /tmp/base/build -j2`, then /tmp/base/build/nprbench.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 3 ] || { sed -n 2,27p "$0" >&2; exit 2; }
base_bin=$(realpath "$1")
new_bin=$(realpath "$2")
out=$3
shift 3
suites=("$@")
[ ${#suites[@]} -gt 0 ] ||
    suites=(default seed tradeoff stability scaling extremes tone lines pencil
            lod)
mkdir -p "$out"
status=0
for s in "${suites[@]}"; do
    cut=$out/$s.suite
    sed -E 's/frames=[0-9]+/frames=2/g; s/warmup=[0-9]+/warmup=0/g;
            s/repeat=[0-9a-z]+/repeat=1/g' "harness/suites/$s.suite" >"$cut"
    for side in base new; do
        bin=$base_bin
        [ $side = new ] && bin=$new_bin
        # a side already run (KEEP=base or KEEP=new): kept, so the base
        # can be run once and several new builds checked against it
        if [ "${KEEP:-}" = $side ] && [ -f "$out/$s-$side/runs.csv" ]; then
            continue
        fi
        rm -rf "$out/$s-$side" "$out/$s-$side.cache"
        NPR_CACHE_DIR=$out/$s-$side.cache "$bin" run "$cut" \
            --out "$out/$s-$side" >"$out/$s-$side.log" 2>&1 || true
    done
    printf "%s: " "$s"
    if python3 - "$out/$s-base" "$out/$s-new" <<'EOF'; then
import csv, filecmp, os, sys
base, new = sys.argv[1], sys.argv[2]
clock = {'fps', 'fps_ci_lo', 'fps_ci_hi', 'rep_fps', 'cpu_ms', 'gpu_ms',
         'load_ms', 'prep_ms', 'setup_ms', 'pareto', 'model_source'}
renamed = {'sil_precision': 'line_precision', 'sil_recall': 'line_recall',
           'sil_scoring': 'line_scoring'}
def rows(d):
    with open(os.path.join(d, 'runs.csv'), newline='') as f:
        return {r['cell']: r for r in csv.DictReader(f)}
def derived(r):
    # line_f1 and line_tol_px as the base's sil_* figures give them
    p, rc = r.get('sil_precision', ''), r.get('sil_recall', '')
    f1 = None
    if p and rc and float(p) + float(rc) > 0:
        f1 = 2 * float(p) * float(rc) / (float(p) + float(rc))
    tol = '1' if r.get('sil_scoring') == 'pixels' else ''
    return f1, tol
a, b = rows(base), rows(new)
bad = []
if set(a) != set(b):
    bad.append('cells differ: %s' % sorted(set(a) ^ set(b))[:10])
for cell in sorted(set(a) & set(b), key=int):
    for col in a[cell]:
        if col in clock or col.startswith('ft_') or col.endswith('_ms'):
            continue
        ncol = renamed.get(col, col) if col not in b[cell] else col
        want, got = a[cell][col], b[cell].get(ncol)
        if col == 'built' and got is not None:
            # Crease sets are derived items built once by the parent since
            # the derived-data registry; older builds made them in each
            # cell's child, which `built` never recorded.
            extra = [i for i in got.split(',') if i.startswith('creases(')
                     and i not in want.split(',')]
            got = ','.join(i for i in got.split(',') if i not in extra)
        if want != got:
            bad.append('cell %s %s: %r != %r' % (cell, ncol,
                                                 a[cell][col][:80],
                                                 str(b[cell].get(ncol))[:80]))
    if 'sil_precision' in a[cell] and 'line_f1' in b[cell]:
        f1, tol = derived(a[cell])
        got = b[cell]['line_f1']
        if (got == '') != (f1 is None) or (
                f1 is not None and abs(float(got) - f1) > 2e-6):
            bad.append('cell %s line_f1: %r, the base gives %r' %
                       (cell, got, f1))
        if b[cell]['line_tol_px'] != tol:
            bad.append('cell %s line_tol_px: %r, the base gives %r' %
                       (cell, b[cell]['line_tol_px'], tol))
frames = 0
for root, _, files in os.walk(os.path.join(base, 'frames')):
    for name in files:
        p = os.path.join(root, name)
        q = os.path.join(new, os.path.relpath(p, base))
        frames += 1
        if not os.path.exists(q) or not filecmp.cmp(p, q, shallow=False):
            bad.append('frame %s differs' % os.path.relpath(p, base))
for root, _, files in os.walk(os.path.join(new, 'frames')):
    for name in files:
        q = os.path.join(root, name)
        if not os.path.exists(os.path.join(base, os.path.relpath(q, new))):
            bad.append('frame %s only in new' % os.path.relpath(q, new))
print('%d cells, %d saved frames compared' % (len(a), frames), end='')
if bad:
    print(': %d differences, first: %s' % (len(bad), '; '.join(bad[:5])))
    sys.exit(1)
print(': the same')
EOF
        echo "same: $s" >>"$out/summary.txt"
    else
        echo "DIFFERENT: $s" >>"$out/summary.txt"
        status=1
    fi
done
exit $status
