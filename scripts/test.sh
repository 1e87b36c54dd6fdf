#!/usr/bin/env bash
# Set up, build everything (tests and benchmarks included) and run every test, then the sanitizer
# subset (scripts/sanitize.sh) and every fuzz target for $CAGEBENCH_FUZZ_SECONDS (default 10) each
# (scripts/fuzz.sh); CAGEBENCH_SANITIZERS=0 leaves those two out.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${CAGEBENCH_BUILD_DIR:-$repo/build}
# ccache hits across clones in different folders: paths inside the repository count relative.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$repo}
# Precompiled headers are cacheable only when ccache may ignore their time stamps.
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
"$repo/scripts/setup.sh"
cmake --build "$build_dir" --parallel "$(nproc)"
(cd "$build_dir" && ctest --output-on-failure --parallel "$(nproc)" --timeout 900)
# A short, repeatable run of every fuzz target: a fixed seed and number of inputs, so that every
# machine tries the same inputs (README.md, "Sanitizers and fuzzing"). CAGEBENCH_FUZZ=0 leaves it
# out; CAGEBENCH_SANITIZERS=1 also runs the sanitizer subset (a second build of the project).
if [[ "${CAGEBENCH_FUZZ:-1}" != 0 ]]; then
  CAGEBENCH_FUZZ_RUNS=${CAGEBENCH_FUZZ_RUNS:-500} bash "$repo/scripts/fuzz.sh"
fi
if [[ "${CAGEBENCH_SANITIZERS:-0}" != 0 ]]; then
  bash "$repo/scripts/sanitize.sh"
fi
