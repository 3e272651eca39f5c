#!/usr/bin/env bash
# Installs the Debian packages nprbench needs (only those missing), then
# configures and builds it into build/. Safe to run again: it skips what is
# done. Run as root or as a user with sudo.
#
#   harness/setup.sh                 Release build in build/
#   BUILD_DIR=b BUILD_TYPE=Debug harness/setup.sh
#   BUILD_DIR=build-asan NPR_SANITIZE=ON harness/setup.sh
#                                    ASan + UBSan build (what .ci/run tests)
#   FUZZ_BUILD_DIR=bf harness/setup.sh   the libFuzzer tree (default build-fuzz)
set -euo pipefail

cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
build_type=${BUILD_TYPE:-Release}
sanitize=${NPR_SANITIZE:-OFF}

# Everything the build, the tests and the suites use. The Mesa packages
# give EGL surfaceless and OSMesa on llvmpipe, so no GPU is needed;
# glmark2-data and assimp-testmodels provide the `standard` model set.
packages=(
    gcc g++ make cmake pkg-config
    libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libosmesa6-dev
    libopenimageio-dev libassimp-dev libcglm-dev libmeshoptimizer-dev
    libcmocka-dev glmark2-data assimp-testmodels
    libxxhash-dev  # the mesh cache's checksums
    dpkg-dev  # the .deb (cpack, tests/test_install.sh): dpkg-shlibdeps
    python3  # the tests check env.json with its json module
    parallel  # the shard test runs two shards at once with GNU parallel
    clang libclang-rt-14-dev  # the libFuzzer build in build-fuzz/ (fuzz/)
    fonts-dejavu-core  # the labels of contact sheets (npr_image_sheet)
    gnuplot-nox  # nprbench report's plots (skipped, and said so, without it)
    chromium  # the report's browser test (tests/test_report_html.py)
    libglfw3-dev libimgui-dev libstb-dev  # nprbench view's window and panel
    xvfb xdotool imagemagick  # the viewer's tests: a virtual display, keys
                              # through XTEST, screenshots of the window
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null |
            grep -q 'install ok installed'; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" -eq 0 ]; then
        sudo=()
    elif command -v sudo >/dev/null 2>&1; then
        sudo=(sudo)
    else
        echo "setup: these Debian packages are missing and installing them" \
             "needs root or sudo: ${missing[*]}" >&2
        exit 1
    fi
    echo "setup: installing ${missing[*]}" >&2
    "${sudo[@]}" apt-get update -qq
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
        apt-get install -y -qq "${missing[@]}"
fi

# With clang, first the libFuzzer build (fuzz/): only the library and the
# fuzz targets. The main build's CTest runs its bounded fuzz runs as
# fuzz_smoke when this tree exists (tests/CMakeLists.txt). The sanitizer
# build does not repeat them.
fuzz_args=()
if [ "$sanitize" = OFF ] && command -v clang >/dev/null 2>&1; then
    fuzz_dir=${FUZZ_BUILD_DIR:-build-fuzz}
    case $fuzz_dir in /*) ;; *) fuzz_dir=$PWD/$fuzz_dir ;; esac
    CC=clang CXX=clang++ cmake -S . -B "$fuzz_dir" -DNPR_FUZZ=ON \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
    cmake --build "$fuzz_dir" -j"$(nproc)"
    fuzz_args=(-DNPR_FUZZ_DIR="$fuzz_dir")
fi

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" \
    -DNPR_SANITIZE="$sanitize" "${fuzz_args[@]}" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
