#!/usr/bin/env bash
# Builds the libFuzzer programs (fuzz/CMakeLists.txt: clang, the readers instrumented, the rest
# linked from the ordinary build, which is built first) and runs every fuzz target
# (fuzz/README.md) for SECONDS each (default 60) on its seed corpus and kept regression inputs;
# with CAGEBENCH_FUZZ_RUNS=N instead N inputs each from seed 1 (the same inputs on every machine).
#   scripts/fuzz.sh [SECONDS] [TARGET...]      (targets: the names of fuzz/corpus/*)
# Folders: $CAGEBENCH_FUZZ_BUILD_DIR (default build-fuzz/), the ordinary build
# $CAGEBENCH_BUILD_DIR (default build/, configured by scripts/setup.sh).
# New inputs the fuzzer finds go to BUILD/fuzz-corpus/TARGET (the repository's corpus is only
# read). A crash, a sanitizer report, an uncaught exception, an input taking over 10 s or a
# process over the memory limit fails the script, naming the reproducer (BUILD/fuzz-findings/);
# replay it with BUILD/fuzz_TARGET FILE, and keep it as tests/fuzz_regressions/TARGET/NAME once
# fixed.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${CAGEBENCH_FUZZ_BUILD_DIR:-$repo/build-fuzz}
library_build=${CAGEBENCH_BUILD_DIR:-$repo/build}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$repo}
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
seconds=${1:-60}
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: SECONDS must be a positive integer (got '$seconds')" >&2; exit 2; }
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then
  for dir in "$repo"/fuzz/corpus/*/; do targets+=("$(basename "$dir")"); done
fi
for t in "${targets[@]}"; do
  [[ -d "$repo/fuzz/corpus/$t" ]] || { echo "fuzz.sh: no fuzz target '$t' (no fuzz/corpus/$t)" >&2; exit 2; }
done

# The longest input per target: binary meshes and result files are larger than the rest.
max_len() {
  case "$1" in
    mesh_stl | mesh_ply | mesh_glb | mesh_gltf | mesh_dae | cloud_ply | cloud_pcd) echo 16384 ;;
    scene_result | results | suite) echo 20000 ;;
    *) echo 8192 ;;
  esac
}

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (scripts/setup.sh installs it)" >&2; exit 1; }
[[ -f "$library_build/build.ninja" ]] || { echo "fuzz.sh: $library_build is not configured (run scripts/setup.sh)" >&2; exit 1; }
jobs=${CAGEBENCH_JOBS:-$(nproc)}
cmake --build "$library_build" --parallel "$jobs" --target cagebench_app >/dev/null
if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$repo/fuzz" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
    -DCAGEBENCH_LIBRARY_BUILD="$library_build" >/dev/null
fi
cmake --build "$build_dir" --parallel "$jobs" --target "${targets[@]/#/fuzz_}" >/dev/null
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$repo/fuzz/lsan-suppressions.txt}
failed=()
for t in "${targets[@]}"; do
  work="$build_dir/fuzz-corpus/$t"
  findings="$build_dir/fuzz-findings/$t"
  mkdir -p "$work" "$findings"
  dirs=("$work" "$repo/fuzz/corpus/$t")
  [[ -d "$repo/tests/fuzz_regressions/$t" ]] && dirs+=("$repo/tests/fuzz_regressions/$t")
  dict=()
  [[ -f "$repo/fuzz/dict/$t.dict" ]] && dict=(-dict="$repo/fuzz/dict/$t.dict")
  log="$findings/fuzz.log"
  start=$(date +%s)
  if [[ -n "${CAGEBENCH_FUZZ_RUNS:-}" ]]; then
    budget=(-runs="$CAGEBENCH_FUZZ_RUNS" -seed=1)
  else
    budget=(-max_total_time="$seconds")
  fi
  if "$build_dir/fuzz_$t" "${budget[@]}" -timeout=10 -rss_limit_mb=1024 \
    -max_len="$(max_len "$t")" -artifact_prefix="$findings/" -print_final_stats=1 \
    "${dict[@]}" "${dirs[@]}" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    echo "fuzz $t: ok, $runs runs in $(($(date +%s) - start)) s"
  else
    reproducer=$(grep -o "Test unit written to .*" "$log" | tail -1 | sed 's/Test unit written to //' || true)
    what=$(grep -m1 -o 'ERROR: .*\|runtime error: .*\|ALARM: .*' "$log" || true)
    echo "fuzz $t: FAILED (${what:-see the log})" >&2
    echo "  reproducer: ${reproducer:-none written}; log: $log" >&2
    failed+=("$t")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz.sh: findings in ${failed[*]}" >&2
  exit 1
fi
