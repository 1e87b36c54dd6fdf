#!/usr/bin/env bash
# Builds the project with AddressSanitizer and UndefinedBehaviorSanitizer (GCC, Release,
# CAGEBENCH_SANITIZE=ON, its own folder $CAGEBENCH_ASAN_BUILD_DIR, default build-asan/, ccache)
# and runs a fast subset of the tests in it; any sanitizer report fails the run (halt_on_error;
# leaks too, but for the OpenGL driver's own allocation listed in scripts/lsan-suppressions.txt).
# The command-line tests run the sanitized cagebench program. Only the subset's targets are built.
#   scripts/sanitize.sh [TEST...]      (default: the subset below; names of tests/test_*.cpp)
# CAGEBENCH_JOBS (default: the core count) compiles and test programs run at a time.
# The subset: the readers (meshes, point clouds, scenes, result files), the JSON validation, the
# certificate, necks, surface loops, the command-line tests of input and output (intake, object,
# safe writing, gripper), and every fuzz target's replay of its corpus and regression inputs.
# The simulation, planning, rendering, repair and suite tests are left out: under the sanitizers
# they alone take longer than the rest of CI.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${CAGEBENCH_ASAN_BUILD_DIR:-$repo/build-asan}
tests=("$@")
if ((${#tests[@]} == 0)); then
  tests=(test_mesh_io test_point_cloud test_scene test_stage_results test_names test_linking
    test_certificate test_necks test_caging_loops test_intake_cli test_object_cli
    test_safe_writing test_gripper)
fi
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$repo}
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S "$repo" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
    -DCAGEBENCH_SANITIZE=ON -DCAGEBENCH_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build_dir" --parallel "${CAGEBENCH_JOBS:-$(nproc)}" --target "${tests[@]}" fuzz_targets
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$repo/scripts/lsan-suppressions.txt}
export CAGEBENCH_SOURCE_DIR=$repo
logs="$build_dir/sanitize-logs"
rm -rf "$logs"
mkdir -p "$logs"
# Each test program runs whole (one process, its shared fixtures computed once), as many at a time
# as there are cores; then the fuzz replays through ctest.
run_one() {
  local start=$SECONDS
  if "$1/tests/$2" >"$3/$2.log" 2>&1; then
    echo "sanitize $2: ok ($((SECONDS - start)) s)"
  else
    echo "sanitize $2: FAILED ($((SECONDS - start)) s), log $3/$2.log" >&2
    return 1
  fi
}
export -f run_one
status=0
printf '%s\n' "${tests[@]}" | xargs -P "${CAGEBENCH_JOBS:-$(nproc)}" -I{} bash -c 'run_one "$0" {} "$1"' "$build_dir" "$logs" || status=1
(cd "$build_dir" && ctest --parallel "${CAGEBENCH_JOBS:-$(nproc)}" --timeout 300 -R '^fuzz_replay_' --output-on-failure \
  >"$logs/fuzz_replay.log" 2>&1) && echo "sanitize fuzz replays: ok" ||
  { echo "sanitize fuzz replays: FAILED, log $logs/fuzz_replay.log" >&2; status=1; }
if ((status)); then
  for log in "$logs"/*.log; do grep -l -m1 "ERROR: \(Address\|Leak\)Sanitizer\|runtime error:" "$log" || true; done |
    sed 's/^/sanitize: sanitizer report in /' >&2
  exit 1
fi
echo "sanitize: ok (${#tests[@]} test programs and the fuzz replays)"
