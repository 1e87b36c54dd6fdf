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
# The sanitizer subset and a short run of every fuzz target (README.md, "Sanitizers and fuzzing").
if [[ "${CAGEBENCH_SANITIZERS:-1}" != 0 ]]; then
  bash "$repo/scripts/sanitize.sh"
  bash "$repo/scripts/fuzz.sh" "${CAGEBENCH_FUZZ_SECONDS:-10}"
fi
