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
# --- The viewer's three.js and the Python module ---
# three.js for the viewer pages, as package-lock.json pins it, from the npm registry (npm ci, only
# when node_modules does not hold that version yet); npm from Debian when it is missing.
if ! command -v npm >/dev/null; then
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends npm >/dev/null
fi
if ! cmp -s "$repo/package-lock.json" "$repo/node_modules/.package-lock.json" 2>/dev/null &&
  ! (cd "$repo" && node -e 'const l=require("./package-lock.json"),i=require("./node_modules/.package-lock.json");process.exit(JSON.stringify(l.packages["node_modules/three"])===JSON.stringify(i.packages["node_modules/three"])?0:1)' 2>/dev/null); then
  (cd "$repo" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  echo "setup: three.js installed into $repo/node_modules"
fi
# The module is built into $build_dir/python (for Debian's /usr/bin/python3). A cagebench.pth in
# the site-packages of Debian's python3 and of the python3 on PATH (when another, e.g. pyenv's)
# puts that folder on their path, and for the other one Debian's dist-packages too (NumPy), so
# that `python3 -c "import cagebench"` works once the build has run.
for py in /usr/bin/python3 "$(command -v python3 || true)"; do
  [[ -n "$py" && -x "$py" ]] || continue
  "$py" - "$build_dir/python" <<'PY'
import os, site, sys
lines = [sys.argv[1]]
if sys.executable != "/usr/bin/python3" and os.path.isdir("/usr/lib/python3/dist-packages"):
    lines.append("/usr/lib/python3/dist-packages")
text = "".join(line + "\n" for line in lines)
dirs = [d for d in site.getsitepackages() if "site-packages" in d or d.startswith("/usr/local")]
dirs.append(site.getusersitepackages())
for d in dirs:
    try:
        os.makedirs(d, exist_ok=True)
        path = os.path.join(d, "cagebench.pth")
        if not (os.path.isfile(path) and open(path).read() == text):
            with open(path + ".tmp", "w") as f:
                f.write(text)
            os.replace(path + ".tmp", path)
            print(f"setup: {path} puts {sys.argv[1]} on the path of {sys.executable}")
        break
    except OSError:
        continue
PY
done
echo "setup: ok (build: $build_dir, meshes: $mesh_dir)"
