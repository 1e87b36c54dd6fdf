#!/usr/bin/env bash
# Soak run of the escape trials on the default suite's certified cages (docs/soak.md): many rigid
# and deformable trials per scene, at the suite's settings (1 s simulated per trial), each set of
# trials in chunks so that an interrupted run keeps what finished and a rerun resumes it.
#
#   scripts/soak.sh [--rigid N] [--deformable M] [--chunk C] [--out DIR] [--cagebench BIN]
#                   [--scenes "a b c"] [--summary]
#
# N rigid and M deformable trials in all, split evenly over the scenes (default 10000 and 1000
# over dumbbell, queen, bear_synth, monitor_two_hands, mug_handle), in chunks of C trials
# (default 200); chunk k runs `cagebench escape SCENE --seed k+1`, so chunk 0 is the suite's own
# trials; the cage's synthesis gets 600 s (--synth-time-limit) so that a loaded machine reaches
# the same certified cage as an idle one. Each chunk's JSON is written to DIR (default soak/) under a temporary name and renamed
# when complete; a chunk already there is skipped. Runs at nice 19, one process at a time.
# --summary only prints the table of what DIR holds (trials, escapes, unstable, largest strain,
# wall time per scene).
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
rigid=10000
deformable=1000
chunk=200
out="soak"
bin="$root/build/bench/cagebench"
scenes="dumbbell queen bear_synth monitor_two_hands mug_handle"
summary_only=0

usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; }
need() { [[ $# -ge 2 && -n "$2" ]] || { echo "soak.sh: $1 needs a value" >&2; exit 2; }; }
count() { [[ "$2" =~ ^[0-9]+$ ]] || { echo "soak.sh: $1 must be a whole number, got '$2'" >&2; exit 2; }; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rigid) need "$@"; count "$1" "$2"; rigid="$2"; shift 2 ;;
    --deformable) need "$@"; count "$1" "$2"; deformable="$2"; shift 2 ;;
    --chunk) need "$@"; count "$1" "$2"; chunk="$2"; shift 2 ;;
    --out) need "$@"; out="$2"; shift 2 ;;
    --cagebench) need "$@"; bin="$2"; shift 2 ;;
    --scenes) need "$@"; scenes="$2"; shift 2 ;;
    --summary) summary_only=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "soak.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$chunk" -ge 1 ]] || { echo "soak.sh: --chunk must be at least 1" >&2; exit 2; }
read -r -a scene_list <<<"$scenes"
[[ ${#scene_list[@]} -ge 1 ]] || { echo "soak.sh: --scenes is empty" >&2; exit 2; }
for s in "${scene_list[@]}"; do
  [[ -f "$root/scenes/$s.json" ]] || { echo "soak.sh: no scene scenes/$s.json" >&2; exit 2; }
done
mkdir -p "$out"

# run_part KIND TOTAL [extra escape options]: TOTAL trials over the scenes, chunk-major so that
# every scene advances together.
run_part() {
  local kind="$1" total="$2"
  shift 2
  local per_scene=$(((total + ${#scene_list[@]} - 1) / ${#scene_list[@]}))
  local chunks=$(((per_scene + chunk - 1) / chunk))
  for ((k = 0; k < chunks; ++k)); do
    local n=$((per_scene - k * chunk < chunk ? per_scene - k * chunk : chunk))
    for s in "${scene_list[@]}"; do
      local file="$out/${kind}_${s}_$(printf %04d "$k").json"
      [[ -f "$file" ]] && continue
      local start end
      start=$(date +%s.%N)
      nice -n 19 "$bin" escape "$root/scenes/$s.json" --no-control --sim-time 1 --trials "$n" \
        --seed $((k + 1)) --synth-time-limit 600 "$@" --json >"$file.partial"
      end=$(date +%s.%N)
      python3 - "$file.partial" "$start" "$end" <<'EOF'
import json, sys
path, start, end = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
with open(path) as f:
    report = json.load(f)
report["soak_wall_s"] = end - start
with open(path, "w") as f:
    json.dump(report, f)
EOF
      mv "$file.partial" "$file"
      echo "$(date -u +%H:%M:%S) $kind $s chunk $k: $n trials"
    done
  done
}

if [[ "$summary_only" -eq 0 ]]; then
  [[ -x "$bin" ]] || { echo "soak.sh: no cagebench at $bin (--cagebench)" >&2; exit 2; }
  [[ "$rigid" -gt 0 ]] && run_part rigid "$rigid"
  [[ "$deformable" -gt 0 ]] && run_part deformable "$deformable" --deformable
fi

python3 - "$out" "${scene_list[@]}" <<'EOF'
import glob, json, os, sys
out, scenes = sys.argv[1], sys.argv[2:]
print("| scene | kind | trials | escapes | unstable | deformed trials | max strain | wall s | wall s per trial | chunks left out (cage not certified) |")
print("|---|---|---|---|---|---|---|---|---|---|")
for kind in ("rigid", "deformable"):
    for scene in scenes:
        files = sorted(glob.glob(os.path.join(out, f"{kind}_{scene}_[0-9][0-9][0-9][0-9].json")))
        if not files:
            continue
        trials = escapes = unstable = deformed = uncertified = 0
        strain = wall = 0.0
        for path in files:
            with open(path) as f:
                r = json.load(f)
            c = r["caged"]
            if not r.get("certified"):  # trials on another configuration: not the soak's
                uncertified += 1
                continue
            trials += c["trials"]
            escapes += c["escapes"]
            unstable += c["unstable"]
            deformed += c.get("deformed_trials", 0)
            strain = max(strain, c.get("max_strain", 0.0))
            wall += r["soak_wall_s"]
        row = [scene, kind, trials, escapes, unstable,
               deformed if kind == "deformable" else "", f"{strain:.3g}" if kind == "deformable" else "",
               f"{wall:.0f}", f"{wall / trials:.3f}" if trials else "", uncertified]
        print("| " + " | ".join(str(x) for x in row) + " |")
EOF
