#!/usr/bin/env bash
# Builds the project with AddressSanitizer and UndefinedBehaviorSanitizer (GCC, Release,
# CAGEBENCH_SANITIZE=ON: the project's files instrumented at -O1 but the few CGAL algorithm
# wrappers of CMakeLists.txt's CAGEBENCH_UNINSTRUMENTED, which keep the ordinary build's flags and
# so come from ccache after an ordinary build; its own folder $CAGEBENCH_ASAN_BUILD_DIR, default
# build-asan/) and runs a fast subset of the tests in it; any sanitizer report fails the run
# (halt_on_error; leaks too, but for the OpenGL driver's and assimp's own allocations listed in
# scripts/lsan-suppressions.txt and fuzz/lsan-suppressions.txt). The command-line tests run the
# sanitized cagebench program. Only the subset's targets are built. scripts/test.sh runs it after
# the ordinary tests (docs/sanitizers.md).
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
# A run without instrumentation would pass without checking anything: every library and program
# built must call into both runtimes (the uninstrumented files are a few of several per library).
for binary in "$build_dir"/*/libcagebench_*.so "$build_dir/bench/cagebench" "${tests[@]/#/$build_dir/tests/}"; do
  symbols=$(nm -D --undefined-only "$binary")
  if ! grep -q '__asan_report_' <<<"$symbols" || ! grep -q '__ubsan_handle_' <<<"$symbols"; then
    echo "sanitize: $binary is not instrumented (no AddressSanitizer or UBSan checks)" >&2
    exit 1
  fi
done
logs="$build_dir/sanitize-logs"
rm -rf "$logs"
mkdir -p "$logs"
# The first report ends its process with abort() (SIGABRT), for both runtimes: a status no test
# expects of a program it starts (0, 1 or 2), so that a report in a cagebench program a
# command-line test starts fails that test too. (The runtimes' log_path does not reach every report
# when both are linked into one program, so the logs are searched for reports instead, below.)
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=1}
# One UBSan report inside a library's header is suppressed (scripts/ubsan-suppressions.txt says
# which and why).
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1:suppressions=$repo/scripts/ubsan-suppressions.txt}
# Leaks inside two libraries, not the project's: the OpenGL driver's context set-up
# (scripts/lsan-suppressions.txt) and assimp's importers giving up on a malformed file, which the
# command-line tests and the fuzz replays give it on purpose (fuzz/lsan-suppressions.txt).
suppressions="$logs/lsan-suppressions.txt"
cat "$repo/scripts/lsan-suppressions.txt" "$repo/fuzz/lsan-suppressions.txt" >"$suppressions"
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$suppressions}
export CAGEBENCH_SOURCE_DIR=$repo
# The tests' own content store, emptied first, so that every tet mesh, distance field and skeleton
# the subset uses is computed by the sanitized build, not read from an earlier ordinary run.
export CAGEBENCH_CACHE_DIR="$build_dir/sanitize-cache"
rm -rf "$CAGEBENCH_CACHE_DIR"
# Each test program runs whole (one process, its shared fixtures computed once), as many at a time
# as there are cores; then the fuzz replays through ctest.
# The tests a program leaves out here (a GoogleTest negative filter): the noisy dumbbell's Poisson
# reconstruction runs several times slower instrumented and overruns the 30 s the program gives
# that child process (the sphere's reconstruction tests stay in).
skipped_tests() {
  case "$1" in
    test_point_cloud) echo "Reconstruction.NoisyDumbbellKeepsItsNeckAndIsCaged" ;;
  esac
}
export -f skipped_tests
run_one() {
  local start=$SECONDS skipped
  skipped=$(skipped_tests "$2")
  if "$1/tests/$2" ${skipped:+"--gtest_filter=-$skipped"} >"$3/$2.log" 2>&1; then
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
reported=$(grep -l -E "ERROR: (Address|Leak)Sanitizer|runtime error:" "$logs"/*.log || true)
if [[ -n "$reported" ]]; then
  sed 's/^/sanitize: sanitizer report in /' <<<"$reported" >&2
  status=1
fi
if ((status)); then
  echo "sanitize: FAILED" >&2
  exit 1
fi
echo "sanitize: ok (${#tests[@]} test programs and the fuzz replays, no sanitizer report)"
