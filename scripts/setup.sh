#!/usr/bin/env bash
# Shared set-up for scripts/run.sh and scripts/test.sh: installs the Debian packages that are
# missing (as root), then builds Release into build/. Idempotent and quick when nothing changed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

packages=(
  build-essential cmake ninja-build pkg-config
  libembree-dev libopenimageio-dev openimageio-tools libglm-dev libopencv-dev
  libtinygltf-dev libstb-dev nlohmann-json3-dev libtbb-dev libcli11-dev
  libdraco-dev libmeshoptimizer-dev libassimp-dev libfmt-dev libwebp-dev libavif-dev
  libnanoflann-dev
  libgtest-dev libgmock-dev libbenchmark-dev ffmpeg chromium clang-format
  slurm-wlm munge
)
# slurm-wlm and munge: the Slurm test (tests/cli/slurm_test.cpp) starts its own single-node
# cluster from them.
# FLYPATH_FUZZ=1: also clang and libFuzzer's runtime, for scripts/fuzz.sh.
if [ "${FLYPATH_FUZZ:-}" = 1 ]; then
  packages+=(clang-14 libclang-rt-14-dev)
fi
if [ "${FLYPATH_EXTRA_PACKAGES:-}" != "" ]; then
  read -r -a extra <<<"$FLYPATH_EXTRA_PACKAGES"
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    echo "flypath: installing ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "flypath: missing Debian packages; install them as root with:" >&2
    echo "  apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi

build_dir=${FLYPATH_BUILD_DIR:-build}
jobs=${FLYPATH_JOBS:-$(nproc)}
if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release ${FLYPATH_CMAKE_ARGS:-} >/dev/null
fi
cmake --build "$build_dir" -j "$jobs"
