#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds and runs tests/consumer against it.
set -euo pipefail
build_dir=$1 source_dir=$2 mesh=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
out=$("$work/build/consumer" "$mesh")
echo "consumer: $out"
[[ "$out" == "12 solid caged" ]]
