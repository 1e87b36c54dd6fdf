#!/usr/bin/env bash
# The project's main job: set up, build in Release, and run the default suite.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${CAGEBENCH_BUILD_DIR:-$repo/build}
# ccache hits across clones in different folders: paths inside the repository count relative.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$repo}
# Precompiled headers are cacheable only when ccache may ignore their time stamps.
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
"$repo/scripts/setup.sh"
cmake --build "$build_dir" --parallel "$(nproc)" --target cagebench
exec "$repo/scripts/main-job.sh" "$build_dir/bench/cagebench"
