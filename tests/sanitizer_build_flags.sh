#!/usr/bin/env bash
# The sanitizer build's compile commands (docs/sanitizers.md), from two fresh configurations of
# the source tree, an ordinary one and one with -DCAGEBENCH_SANITIZE=ON:
# - every file is compiled with -fsanitize=address, -fsanitize=undefined, a last -O1 and
#   -DEIGEN_MALLOC_ALREADY_ALIGNED=1 (Eigen's ordinary allocator), but the four documented CGAL
#   wrappers;
# - those four have the ordinary build's command line, word for word once the build folder's name
#   is replaced, so that ccache gives the ordinary build's objects.
#   tests/sanitizer_build_flags.sh SOURCE_DIR
set -euo pipefail
source_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for kind in build build-asan; do
  sanitize=OFF
  [[ $kind == build-asan ]] && sanitize=ON
  cmake -S "$source_dir" -B "$work/$kind" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCAGEBENCH_SANITIZE=$sanitize -DCAGEBENCH_BUILD_PYTHON=OFF -DCAGEBENCH_BUILD_BENCHMARKS=OFF \
    -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$work/$kind.log" 2>&1 ||
    { cat "$work/$kind.log" >&2; exit 1; }
done
python3 - "$source_dir" "$work" <<'EOF'
import json, os, shlex, sys

source_dir, work = os.path.realpath(sys.argv[1]), sys.argv[2]
expected_uninstrumented = {"mesh/tet_mesh.cpp", "mesh/wrap.cpp", "mesh/repair.cpp",
                           "features/skeleton.cpp"}

def commands(kind):
    build = os.path.join(work, kind)
    with open(os.path.join(build, "compile_commands.json")) as f:
        entries = json.load(f)
    # The build folder's own name is the one difference allowed between the two trees.
    return {(e["file"].replace(build, "BUILD"), e["output"] if "output" in e else ""):
            e["command"].replace(build, "BUILD") for e in entries}

ordinary, sanitized = commands("build"), commands("build-asan")
failures, uninstrumented = [], set()
for (file, output), command in sorted(sanitized.items()):
    words = shlex.split(command)
    name = os.path.relpath(file, source_dir) if file.startswith(source_dir + "/") else file
    if "-fsanitize=address" in words:
        levels = [w for w in words if w.startswith("-O")]
        if "-fsanitize=undefined" not in words or not levels or levels[-1] != "-O1":
            failures.append(f"{name}: instrumented, but not with UBSan at -O1")
        if "-DEIGEN_MALLOC_ALREADY_ALIGNED=1" not in words:
            failures.append(f"{name}: instrumented, but with Eigen's sanitizer allocator")
        continue
    uninstrumented.add(name)
    if any(w.startswith("-fsanitize") for w in words):
        failures.append(f"{name}: some sanitizer but not AddressSanitizer")
    if ordinary.get((file, output)) != command:
        failures.append(f"{name}: not compiled as in the ordinary build (ccache cannot share it)")
if uninstrumented != expected_uninstrumented:
    failures.append(f"uninstrumented files {sorted(uninstrumented)}, "
                    f"documented {sorted(expected_uninstrumented)}")
if len(sanitized) < 100:
    failures.append(f"only {len(sanitized)} compile commands")
for failure in failures:
    print("sanitizer_build_flags:", failure, file=sys.stderr)
print(f"sanitizer_build_flags: {len(sanitized)} files, {len(uninstrumented)} uninstrumented")
sys.exit(1 if failures else 0)
EOF
