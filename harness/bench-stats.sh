#!/usr/bin/env bash
# Checks the statistics on the real harness, on this machine: that
# comparisons of identical work come out within noise or cannot-tell at
# the rate their 95% intervals promise, and that real differences are
# found. Not a test: it takes about 45 minutes on a 2-core llvmpipe VM,
# and what it measures is the machine as much as the code. The
# statistics notes (docs/benchmarking.md) give its figures.
#
#   harness/bench-stats.sh [OUT_DIR] [STEP...]
#
# Steps (all by default, in this order):
#   drift   two back-to-back runs of the default suite at repeat=10,
#           compared: compare must name the shift they share on stderr,
#           and with --normalize at least 90% of cells must be
#           within-noise or no-change
#   ab      `nprbench ab` of the binary against itself over
#           set=standard:shade=gooch.vertex,cel.texture (10 pairs a cell):
#           at least 90% within-noise or no-change, with no normalisation
#   power   the same spec run twice, the second while a busy loop holds one
#           of the two cores: without --normalize at least 90% of cells
#           regressed, and the stderr note names the shift as shared
#   inrun   20 runs of one spec with a base cell, a cell of identical cost
#           and cells at +10% and +30% (test.busy, whose frame is mostly a
#           busy wait): the +10% and +30% ratios' intervals exclude 1 in at
#           least 17 of 20 runs, the identical cell's includes 1 in at least
#           17 of 20
#
# Every step writes its run directories under OUT_DIR (default
# results/bench-stats-UTCTIME) and one line PASS or FAIL with its figures
# to OUT_DIR/summary.txt. Exit status 0 when every step run passed.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${NPRBENCH:-build/nprbench}
out=${1:-results/bench-stats-$(date -u +%Y%m%dT%H%M%SZ)}
shift || true
steps=("$@")
[ ${#steps[@]} -gt 0 ] || steps=(drift ab power inrun)
[ -x "$bin" ] || { echo "bench-stats: no $bin: build first (harness/setup.sh)" >&2; exit 2; }
mkdir -p "$out"
summary=$out/summary.txt
failed=0

say() { echo "$*" | tee -a "$summary"; }

# Fractions of compare.csv's verdicts: prints "N of M VERDICT[|VERDICT...]".
count_verdicts() { # compare.csv verdict-regex
    python3 - "$1" "$2" <<'EOF'
import csv, re, sys
rows = [r for r in csv.DictReader(open(sys.argv[1]))
        if r['verdict'] not in ('missing-in-base', 'missing-in-new', 'not-compared')]
hit = sum(1 for r in rows if re.fullmatch(sys.argv[2], r['verdict']))
print(hit, len(rows))
EOF
}

# PASS when at least pct% of the rows hold: "at_least HIT TOTAL PCT".
at_least() { python3 -c "import sys; h,t,p=map(float,sys.argv[1:]); sys.exit(0 if t>0 and h>=p/100*t else 1)" "$@"; }

verdict() { # name hit total pct what
    if at_least "$2" "$3" "$4"; then
        say "PASS $1: $2 of $3 $5 (needs >= $4%)"
    else
        say "FAIL $1: $2 of $3 $5 (needs >= $4%)"
        failed=1
    fi
}

step_drift() {
    local suite=$out/default-repeat10.suite
    sed 's/:repeat=[0-9]*/:repeat=10/' harness/suites/default.suite >"$suite"
    "$bin" run "$suite" --out "$out/drift-1" >"$out/drift-1.log" 2>&1
    "$bin" run "$suite" --out "$out/drift-2" >"$out/drift-2.log" 2>&1
    "$bin" compare "$out/drift-1" "$out/drift-2" --out "$out/drift-plain.csv" \
        >"$out/drift-plain.txt" 2>"$out/drift-plain.stderr"
    "$bin" compare "$out/drift-1" "$out/drift-2" --normalize \
        --out "$out/drift-norm.csv" >"$out/drift-norm.txt" \
        2>"$out/drift-norm.stderr"
    read -r moved total < <(count_verdicts "$out/drift-plain.csv" 'improved|regressed')
    say "     drift: without --normalize $moved of $total cells improved or regressed"
    if grep -q 'every cell shares' "$out/drift-plain.stderr"; then
        say "     drift: compare's stderr: $(grep 'every cell shares' "$out/drift-plain.stderr" | cut -c1-160)"
    else
        say "     drift: compare's stderr names no shared shift (the runs did not move together)"
    fi
    say "     drift: $(grep -i 'shared shift\|tau' "$out/drift-norm.txt" | head -2 | tr '\n' ' ')"
    read -r hit total < <(count_verdicts "$out/drift-norm.csv" 'within-noise|no-change')
    verdict drift "$hit" "$total" 90 "within-noise or no-change with --normalize"
}

std_spec='set=standard:shade=gooch.vertex,cel.texture:repeat=10:captures=0'

step_ab() {
    "$bin" ab "$bin" "$bin" -b "$std_spec" --pairs 10 --out "$out/ab" \
        >"$out/ab.txt" 2>"$out/ab.stderr"
    read -r hit total < <(count_verdicts "$out/ab/compare.csv" 'within-noise|no-change')
    verdict ab "$hit" "$total" 90 "within-noise or no-change, binary against itself"
}

step_power() {
    "$bin" run -b "$std_spec" --out "$out/power-quiet" >"$out/power-quiet.log" 2>&1
    # one core held by a busy loop for the whole second run
    ( while :; do :; done ) &
    local busy=$!
    trap 'kill $busy 2>/dev/null || true' EXIT
    "$bin" run -b "$std_spec" --out "$out/power-busy" >"$out/power-busy.log" 2>&1
    kill "$busy" 2>/dev/null || true
    trap - EXIT
    "$bin" compare "$out/power-quiet" "$out/power-busy" \
        --out "$out/power.csv" >"$out/power.txt" 2>"$out/power.stderr"
    read -r hit total < <(count_verdicts "$out/power.csv" 'regressed')
    verdict power "$hit" "$total" 90 "regressed with one core busy"
    if grep -q 'every cell shares' "$out/power.stderr"; then
        say "PASS power-note: $(grep 'every cell shares' "$out/power.stderr" | cut -c1-160)"
    else
        say "FAIL power-note: compare's stderr does not name the shift as shared"
        failed=1
    fi
}

step_inrun() {
    # test.spin is test.busy under another name: the base variant of
    # cells that all spin, so that each is compared with the ms=5 cell.
    local spec='model=cube:size=64x64:frames=40:warmup=4:repeat=10:captures=0:ratio_base=test.spin'
    local lines=$out/inrun.suite
    {
        echo "$spec:shade=test.spin:ms=5"
        echo "$spec:shade=test.busy:ms=5,5.5,6.5"
    } >"$lines"
    for i in $(seq 1 20); do
        "$bin" run "$lines" --interleave-seed "$i" --out "$out/inrun-$i" \
            >"$out/inrun-$i.log" 2>&1
    done
    python3 - "$out" "$summary" <<'EOF' || failed=1
import csv, sys
out, summary = sys.argv[1], sys.argv[2]
# cells: 1 base (test.spin ms=5), 2 ms=5, 3 ms=5.5, 4 ms=6.5
excl = {2: 0, 3: 0, 4: 0}
ratios = {2: [], 3: [], 4: []}
for i in range(1, 21):
    for r in csv.DictReader(open(f'{out}/inrun-{i}/ratios.csv')):
        c = int(r['cell'])
        if c in excl and r['ratio_ci_lo']:
            lo, hi = float(r['ratio_ci_lo']), float(r['ratio_ci_hi'])
            excl[c] += not (lo <= 1.0 <= hi)
            ratios[c].append(float(r['ratio']))
ok = excl[3] >= 17 and excl[4] >= 17 and 20 - excl[2] >= 17
med = {c: sorted(v)[len(v) // 2] if v else float('nan') for c, v in ratios.items()}
line = ('%s inrun: intervals exclude 1 in %d of 20 runs at +10%% (median ratio '
        '%.3f), %d of 20 at +30%% (%.3f); include 1 in %d of 20 at the same '
        'cost (%.3f); needs 17, 17 and 17' %
        ('PASS' if ok else 'FAIL', excl[3], med[3], excl[4], med[4],
         20 - excl[2], med[2]))
print(line)
open(summary, 'a').write(line + '\n')
sys.exit(0 if ok else 1)
EOF
}

say "bench-stats $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(hostname), $(nproc) cores, $("$bin" --version 2>/dev/null || echo nprbench)"
for s in "${steps[@]}"; do
    case $s in
    drift | ab | power | inrun)
        t0=$(date +%s)
        "step_$s"
        say "     $s took $(( $(date +%s) - t0 )) s"
        ;;
    *) echo "bench-stats: unknown step $s (drift, ab, power, inrun)" >&2; exit 2 ;;
    esac
done
exit $failed
