#!/usr/bin/env bash
# glmark2-baseline.sh -- reference fps from glmark2 on this machine.
#
# The README's benchmarking notes compare
#     nprbench run -b model=bunny:shade=gooch.vertex:size=512x512
# against this script's output, run on the same machine one after the
# other.  glmark2 here draws the Stanford bunny (69,666 triangles) at
# 512x512 with Mesa's llvmpipe (CPU rasteriser) into an off-screen FBO
# under Xvfb, ending every frame with glFinish().  The model spins about Y
# at 36 deg/s with back faces culled.  The fps is noisy on a shared VM: run
# it more than once and take the median.
#
# Usage: harness/glmark2-baseline.sh [SPEC...]
#   SPEC is a glmark2 benchmark spec, default shading:shading=gouraud:model=bunny
#   (e.g. shading:shading=cel:model=bunny).  Each spec runs for glmark2's
#   default 10 s.
# Output: glmark2's own output, then one line per spec:
#   glmark2 <spec> fps=<N>
# Installs glmark2-x11 and xvfb (Debian) if they are missing.
set -euo pipefail

die() { echo "glmark2-baseline: $*" >&2; exit 1; }

specs=("$@")
[ ${#specs[@]} -gt 0 ] || specs=("shading:shading=gouraud:model=bunny")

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
trap 'rm -f "$log"' EXIT

# Force Mesa's software rasteriser (Xvfb has no DRI, but be explicit).
export LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe

rc=0
xvfb-run -a -s '-screen 0 1024x768x24' \
    glmark2 --off-screen -s 512x512 --frame-end finish "${bench_args[@]}" \
    2>&1 | tee "$log" || rc=$?
[ "$rc" -eq 0 ] || die "glmark2 (under xvfb-run) failed with exit status $rc"

# Strip any terminal colour codes before parsing.
clean=$(sed 's/\x1b\[[0-9;]*m//g' "$log")

if grep -q "^Warning: Scene .* doesn't accept" <<<"$clean"; then
    die "glmark2 rejected an option or value (see 'Warning:' above); spec(s): ${specs[*]}"
fi

renderer=$(printf '%s\n' "$clean" | sed -n 's/^ *GL_RENDERER: *//p' | head -n1)
[ -n "$renderer" ] || die "glmark2 printed no GL_RENDERER"
case "$renderer" in
    *llvmpipe*) ;;
    *) die "renderer is '$renderer', not llvmpipe; the baseline would be meaningless" ;;
esac

# glmark2 prints one result line per benchmark, in order:
#   [scene] opts: FPS: 145 FrameTime: 6.932 ms
# (or "... Unsupported" / "... Set up failed" when it could not run).
mapfile -t results < <(printf '%s\n' "$clean" | grep -E '^\[[^]]+\] ')
[ ${#results[@]} -eq ${#specs[@]} ] ||
    die "expected ${#specs[@]} result line(s) from glmark2, got ${#results[@]}"

out=()
for i in "${!specs[@]}"; do
    fps=$(printf '%s\n' "${results[$i]}" | sed -n 's/.*FPS: *\([0-9][0-9.]*\).*/\1/p')
    [ -n "$fps" ] || die "no FPS for '${specs[$i]}': ${results[$i]}"
    out+=("glmark2 ${specs[$i]} fps=$fps")
done
printf '%s\n' "${out[@]}"
