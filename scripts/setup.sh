#!/usr/bin/env bash
# Idempotent set-up: installs the missing Debian packages, unpacks the packaged meshes into the
# mesh cache, and configures the Release build in build/. Safe to run any number of times.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${CAGEBENCH_BUILD_DIR:-$repo/build}
mesh_dir=${CAGEBENCH_MESH_DIR:-${HOME:-/tmp}/.cache/cagebench/meshes}

missing=()
while read -r pkg; do
  [[ -z "$pkg" || "$pkg" == \#* ]] && continue
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done < "$repo/scripts/packages.txt"
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

archive=/usr/share/doc/libcgal-dev/data.tar.gz
# The meshes (data/meshes) and point clouds (data/points_3) of libcgal-demo, in one folder; the
# marker's name changes when the set unpacked does.
if [[ ! -f "$mesh_dir/.unpacked-meshes-points" ]]; then
  [[ -f "$archive" ]] || { echo "setup: $archive not found (package libcgal-demo)" >&2; exit 1; }
  mkdir -p "$(dirname "$mesh_dir")"
  tmp=$(mktemp -d "$(dirname "$mesh_dir")/.meshes.XXXXXX")
  tar xzf "$archive" -C "$tmp" --strip-components=2 data/meshes data/points_3
  touch "$tmp/.unpacked-meshes-points"
  rm -rf "$mesh_dir"
  mv "$tmp" "$mesh_dir"
  echo "setup: meshes and point clouds unpacked into $mesh_dir"
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  cmake -S "$repo" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
fi
echo "setup: ok (build: $build_dir, meshes: $mesh_dir)"
