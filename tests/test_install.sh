#!/usr/bin/env bash
# nprbench installed, away from its source tree (CTest: install). Proves:
# - `cmake --install BUILD --prefix P` puts the binary in P/bin, every
#   suite of harness/suites in P/share/nprbench/suites and bash's
#   completion in P/share/bash-completion/completions/nprbench;
# - that tree, moved to another folder after installing, works from a
#   folder of its own: `nprbench --version` and `nprbench version` name
#   the project's version and the revision the build compiled in; `list
#   suites` lists the moved tree's suites folder, not the source tree's;
#   `nprbench run NAME` runs a suite that only the moved tree holds, into
#   ./results/runs of the current folder, with every row ok and env.json's
#   git_revision, binary_revision and git_dirty those of the build, and
#   without running git (a git on PATH that records its calls is never
#   called);
# - where the system lets a mount namespace be made (unshare), the same
#   run with the source and build trees hidden under empty folders;
# - `cpack --config BUILD/CPackConfig.cmake -G DEB` makes a .deb whose
#   Depends names the package of every library the binary links (readelf,
#   ldd, dpkg -S) and of what it loads at run time (the Mesa drivers,
#   libGL), and the tree `dpkg-deb -x` takes out of it passes the same
#   checks.
#
# usage: test_install.sh BUILD_DIR PROJECT_VERSION BUILT_NPRBENCH
set -euo pipefail

build=$(cd "$1" && pwd -P)
version=$2
built=$3
src=$(cd "$(dirname "$0")/.." && pwd -P)
tmp=$(mktemp -d /tmp/nprbench-install.XXXXXX)
tmp=$(cd "$tmp" && pwd -P)
trap 'rm -rf "$tmp"' EXIT
fail() {
    echo "test_install: $*" >&2
    exit 1
}

rev=$(sed -n 's/.*npr_binary_revision\[\] = "\(.*\)";.*/\1/p' \
    "$build/generated/npr_revision.c")
[ -n "$rev" ] || fail "no revision in $build/generated/npr_revision.c"
commit=${rev%%-dirty-*}
case $rev in
*-dirty-*) dirty=True ;;
unknown) dirty=None ;;
*) dirty=False ;;
esac

# A git that leaves a trace, first on PATH.
mkdir "$tmp/trap-bin"
printf '#!/bin/sh\necho "$*" >> "%s/git-ran"\nexit 1\n' "$tmp" \
    >"$tmp/trap-bin/git"
chmod +x "$tmp/trap-bin/git"

tiny="model=cube:shade=gooch.vertex:size=64x64:frames=10:warmup=2"
tiny="$tiny:repeat=1:captures=0"

# The installed binary's environment: the trap git, no NPR_SUITES_DIR, no
# mesh cache (whose folder CTest puts in the build tree).
run_env=(env -u NPR_SUITES_DIR NPR_CACHE_DIR=off
    PATH="$tmp/trap-bin:$PATH")

# Runs the installed binary $bin from folder $work; "$@" is the command
# after the binary.
installed() {
    (cd "$work" && "${run_env[@]}" "$bin" "$@")
}

# The run of `run tiny-NAME` in $work/results/runs: all rows ok, env.json
# naming the build's revision.
check_run() {
    local name=$1 runs
    runs=("$work"/results/runs/tiny-"$name"-*/)
    [ ${#runs[@]} -eq 1 ] && [ -f "${runs[0]}runs.csv" ] ||
        fail "$name: no run directory in $work/results/runs"
    python3 - "${runs[0]}" "$commit" "$rev" "$dirty" <<'EOF' ||
import csv, json, sys
run, commit, rev, dirty = sys.argv[1:]
rows = list(csv.DictReader(open(run + "runs.csv", encoding="utf-8")))
assert len(rows) == 1, rows
assert rows[0]["status"] == "ok", rows[0]
assert float(rows[0]["ft_median_ms"]) > 0, rows[0]
env = json.load(open(run + "env.json", encoding="utf-8"))
assert env["git_revision"] == commit, (env["git_revision"], commit)
assert env["binary_revision"] == rev, (env["binary_revision"], rev)
assert str(env["git_dirty"]) == dirty, (env["git_dirty"], dirty)
EOF
        fail "$name: the run in ${runs[0]} is not as expected (above)"
}

# check_prefix PREFIX NAME: the installed tree under PREFIX, run from a
# fresh folder.
check_prefix() {
    local prefix=$1 name=$2 s out
    bin=$prefix/bin/nprbench
    work=$tmp/work-$name
    mkdir "$work"
    [ -x "$bin" ] || fail "$name: no $bin"
    for s in "$src"/harness/suites/*.suite; do
        cmp -s "$s" "$prefix/share/nprbench/suites/${s##*/}" ||
            fail "$name: ${s##*/} missing from or not the same in" \
                "$prefix/share/nprbench/suites"
    done
    [ -s "$prefix/share/bash-completion/completions/nprbench" ] ||
        fail "$name: no bash completion in $prefix/share/bash-completion"
    printf '# The tiny suite: one cell, in this install tree only.\n%s\n' \
        "$tiny" >"$prefix/share/nprbench/suites/tiny-$name.suite"

    local want="nprbench $version (revision $rev)"
    out=$(installed --version) || fail "$name: --version failed"
    [ "$out" = "$want" ] || fail "$name: --version says '$out', not '$want'"
    out=$(installed version) || fail "$name: version failed"
    [ "$out" = "$want" ] || fail "$name: version says '$out', not '$want'"

    out=$(installed list suites) || fail "$name: list suites failed"
    [ "$(head -n 1 <<<"$out")" = "suites ($prefix/share/nprbench/suites):" ] ||
        fail "$name: list suites reads elsewhere: $(head -n 1 <<<"$out")"
    grep -q "^  tiny-$name " <<<"$out" ||
        fail "$name: list suites does not list tiny-$name: $out"
    grep -q "^  default " <<<"$out" ||
        fail "$name: list suites does not list default: $out"
    out=$(installed help paths) || fail "$name: help paths failed"
    grep -q "installed" <<<"$out" || fail "$name: help paths: $out"

    installed run "tiny-$name" || fail "$name: run tiny-$name failed"
    check_run "$name"
    [ ! -e "$tmp/git-ran" ] ||
        fail "$name: nprbench ran git: $(cat "$tmp/git-ran")"
}

# 1. cmake --install, then the tree moved.
cmake --install "$build" --prefix "$tmp/stage" >/dev/null
mv "$tmp/stage" "$tmp/moved"
check_prefix "$tmp/moved" moved

# 2. The same with the source and build trees out of reach, where a mount
# namespace can be made (as root, or with unprivileged user namespaces).
ns=(unshare -m)
[ "$(id -u)" -eq 0 ] || ns=(unshare -r -m)
mkdir "$tmp/empty" "$tmp/work-hidden"
if "${ns[@]}" mount --bind "$tmp/empty" "$tmp/work-hidden" 2>/dev/null; then
    cp "$tmp/moved/share/nprbench/suites/tiny-moved.suite" \
        "$tmp/moved/share/nprbench/suites/tiny-hidden.suite"
    # The sanitizer build's LeakSanitizer reads its suppressions from the
    # source tree: a copy, to be read once that is hidden.
    lsan=${LSAN_OPTIONS-}
    if [[ :$lsan == *:suppressions=* ]]; then
        supp=:$lsan
        supp=${supp#*:suppressions=}
        supp=${supp%%:*}
        cp "$supp" "$tmp/lsan.supp"
        lsan=${lsan/"suppressions=$supp"/"suppressions=$tmp/lsan.supp"}
    fi
    # the build tree first: it may lie inside the source tree
    "${ns[@]}" "${run_env[@]}" LSAN_OPTIONS="$lsan" sh -c '
        mount --bind "$1" "$3" && mount --bind "$1" "$2" &&
        [ ! -e "$2/harness/suites/default.suite" ] &&
        [ ! -e "$3/CMakeCache.txt" ] &&
        cd "$4" && exec "$5" run tiny-hidden' sh \
        "$tmp/empty" "$src" "$build" "$tmp/work-hidden" \
        "$tmp/moved/bin/nprbench" || fail "hidden: run tiny-hidden failed"
    work=$tmp/work-hidden
    check_run hidden
else
    echo "test_install: no mount namespace here (unshare): the source" \
        "tree stays visible; the moved tree's own suite shows it is not read"
fi

# 3. The .deb.
cpack --config "$build/CPackConfig.cmake" -G DEB -B "$tmp/pkg" \
    >"$tmp/cpack.log" 2>&1 || {
    cat "$tmp/cpack.log" >&2
    fail "cpack failed (above)"
}
debs=("$tmp"/pkg/*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || fail "cpack made no .deb"
depends=$(dpkg-deb -f "${debs[0]}" Depends)
echo "test_install: ${debs[0]##*/} Depends: $depends"
# one package name a line, without versions; alternatives (a | b) each
names=$(tr ',|' '\n\n' <<<"$depends" | sed 's/^ *//; s/[ (].*//')
# every library the binary links itself (its NEEDED entries, found where
# ldd finds them), by the package that holds it: those the packages of
# these need are their packages' Depends
owner() {
    local p=$1 alt
    case $p in /usr/*) alt=${p#/usr} ;; *) alt=/usr$p ;; esac
    { dpkg -S "$p" || dpkg -S "$alt" || dpkg -S "$(readlink -f "$p")"; } \
        2>/dev/null | grep -v '^diversion' | sed -n '1s/[:,].*//p' || true
}
needed=$(readelf -d "$built" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
[ -n "$needed" ] || fail "readelf finds no NEEDED library in $built"
while read -r soname lib; do
    grep -qxF "$soname" <<<"$needed" || continue
    pkg=$(owner "$lib")
    [ -n "$pkg" ] || fail "no package holds $lib (dpkg -S)"
    grep -qxF "$pkg" <<<"$names" ||
        fail "Depends lacks $pkg (for $lib): $depends"
done < <(ldd "$built" | sed -n 's/^[[:space:]]*\([^ ]*\) => \(\/[^ ]*\) .*/\1 \2/p')
# and what it loads at run time: EGL's and GL's Mesa drivers, and libGL
# (the viewer's GL loader opens it)
for pkg in libegl-mesa0 libgl1-mesa-dri libgl1; do
    grep -qxF "$pkg" <<<"$names" || fail "Depends lacks $pkg: $depends"
done
dpkg-deb -x "${debs[0]}" "$tmp/root"
check_prefix "$tmp/root/usr" deb
echo "test_install: ok"
