#!/usr/bin/env bash
# Set up, build everything (tests and benchmarks included) and run every test, then a short run of
# every fuzz target (scripts/fuzz.sh; CAGEBENCH_FUZZ=0 leaves it out) and the sanitizer subset
# (scripts/sanitize.sh, a second build in build-asan/; CAGEBENCH_SANITIZERS=0 leaves it out).
# Any failure, a sanitizer report included, fails the script (README.md, "Sanitizers and fuzzing").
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
# out.
if [[ "${CAGEBENCH_FUZZ:-1}" != 0 ]]; then
  CAGEBENCH_FUZZ_RUNS=${CAGEBENCH_FUZZ_RUNS:-500} bash "$repo/scripts/fuzz.sh"
fi
# The sanitizer subset, after the ordinary build so that the files it leaves uninstrumented come
# from ccache (docs/sanitizers.md, Time: about 25 minutes from a cold cache on 2 cores).
if [[ "${CAGEBENCH_SANITIZERS:-1}" != 0 ]]; then
  bash "$repo/scripts/sanitize.sh"
fi
