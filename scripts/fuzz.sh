#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan into build-fuzz/, writes the
# seed corpora (scripts/fuzz_seeds.py) and runs every target for SECONDS each (default 60) on
# its seeds, the findings kept in tests/data/fuzz/TARGET/ and what earlier runs learned
# (build-fuzz/corpus/TARGET/). Crashes are written to build-fuzz/crashes/TARGET/ and make the
# script exit 1.
#   scripts/fuzz.sh [SECONDS [TARGET...]]   TARGETs (e.g. fuzz_ply) alone, when named
#   scripts/fuzz.sh --ci [SECONDS]   CI's short run (.ci/run): SECONDS (default 25) each, from the
#                                    seeds and kept findings only (nothing learned before)
# Needs clang-14 and libclang-rt-14-dev: FLYPATH_FUZZ=1 scripts/setup.sh installs them.
# FLYPATH_BINARY (default build/flypath, skipped when missing) plans the path.json seed.
# FLYPATH_FUZZ_TIMEOUT (default 10 s): an input taking longer is a hang. libFuzzer times the wall
# clock, so on a machine busy with builds raise it, then time any timeout's input alone.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
ci=0
if [ "${1:-}" = --ci ]; then
  ci=1
  shift
fi
seconds=${1:-$([ "$ci" = 1 ] && echo 25 || echo 60)}
[ $# -gt 0 ] && shift
build=${FLYPATH_FUZZ_BUILD_DIR:-build-fuzz}
jobs=${FLYPATH_JOBS:-$(nproc)}
targets=(fuzz_gltf_text fuzz_gltf_binary fuzz_obj fuzz_ply fuzz_xyz fuzz_las fuzz_formats
  fuzz_scene_file fuzz_path_file fuzz_cli_args)

if ! command -v clang++-14 >/dev/null ||
    ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed"; then
  echo "fuzz.sh: clang++-14 or libFuzzer's runtime (libclang-rt-14-dev) is missing;" \
    "as root run: FLYPATH_FUZZ=1 scripts/setup.sh" >&2
  exit 1
fi
if [ $# -gt 0 ]; then
  targets=("$@")
fi
if [ ! -f "$build/build.ninja" ]; then
  # -O1 with line tables, as ASan recommends (and as the sanitize preset builds): about half the
  # build time of -O2 -g, which CI pays on every run.
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" \
    -DFLYPATH_SANITIZE=ON -DFLYPATH_BUILD_FUZZERS=ON \
    -DFLYPATH_BUILD_TESTS=OFF -DFLYPATH_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j "$jobs" --target "${targets[@]}" fuzz_compressed_seeds

corpus=$build/corpus
rm -rf "$corpus/seeds"  # written afresh, so seeds the generator no longer makes do not linger
python3 scripts/fuzz_seeds.py "$corpus/seeds" "${FLYPATH_BINARY:-$root/build/flypath}"
"$build/fuzz_compressed_seeds" "$corpus/seeds"  # Draco and meshopt glTF seeds
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/scripts/lsan.supp:print_suppressions=0}

failed=()
for target in "${targets[@]}"; do
  seeds=$corpus/seeds/${target#fuzz_}
  # Every finding so far (the unit tests replay them too), less those whose fix is pending
  # (a NAME.skip file beside them).
  kept=$corpus/kept/$target
  rm -rf "$kept"
  mkdir -p "$kept"
  for input in tests/data/fuzz/"${target#fuzz_}"/*; do
    if [ -f "$input" ] && [ "${input%.skip}" = "$input" ] && [ ! -e "$input.skip" ]; then
      cp "$input" "$kept/"
    fi
  done
  work=$corpus/$target     # grows across runs: what the fuzzer learned is kept
  if [ "$ci" = 1 ]; then
    work=$corpus/ci/$target  # CI starts afresh each run
    rm -rf "$work"
  fi
  crashes=$build/crashes/$target
  mkdir -p "$work" "$crashes" "$seeds"
  inputs=("$work" "$seeds" "$kept")  # libFuzzer adds what it learns to the first folder only
  echo "== $target: ${seconds}s" >&2
  # -rss_limit_mb: a run over this, or one allocation over it, is a finding (memory must
  # stay bounded by the limits). -timeout: an input taking longer is a hang.
  if ! "$build/$target" "${inputs[@]}" -dict="$corpus/seeds/${target#fuzz_}.dict" \
      -max_total_time="$seconds" -timeout="${FLYPATH_FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 \
      -artifact_prefix="$crashes/" -print_final_stats=1 2>"$build/$target.log"; then
    failed+=("$target")
    tail -n 40 "$build/$target.log" >&2
  else
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$build/$target.log" >&2 || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]} (inputs in $build/crashes/)" >&2
  exit 1
fi
echo "fuzz.sh: no findings" >&2
