#!/usr/bin/env bash
# Builds the module unit tests (all but cli and scenes) with AddressSanitizer and
# UndefinedBehaviorSanitizer (CMakePresets.json "sanitize", build-sanitize/) and runs them.
# Any sanitizer report fails the run. Extra arguments go to the test executables
# (e.g. --gtest_filter='GltfLoader*').
#   scripts/sanitize.sh [GTEST ARGS...]
# FLYPATH_SANITIZE_TARGETS="flypath_renderer_tests ..." picks other test executables.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build=build-sanitize
jobs=${FLYPATH_JOBS:-$(nproc)}
read -r -a targets <<<"${FLYPATH_SANITIZE_TARGETS:-flypath_core_tests flypath_assets_tests flypath_renderer_tests flypath_scoring_tests flypath_planner_tests flypath_pipeline_tests}"

if [ ! -f "$build/build.ninja" ]; then
  cmake --preset sanitize >/dev/null
fi
# The sanitizer options are set before the build too: gtest_discover_tests runs the executables.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/scripts/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

# The executables directly (not ctest): the other modules' tests are not built here. A
# sanitizer report aborts its executable, which fails the run like a failed test.
failed=()
for t in "${targets[@]}"; do
  echo "== $t (ASan+UBSan)" >&2
  "$build/$t" --gtest_brief=1 "$@" || failed+=("$t")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "sanitize.sh: failures in ${failed[*]} (after ${SECONDS}s)" >&2
  exit 1
fi
echo "sanitize.sh: passed in ${SECONDS}s" >&2
