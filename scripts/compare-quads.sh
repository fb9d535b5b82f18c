#!/usr/bin/env bash
# Quad meshes side by side, in one run on the same targets: this project's
# quadmesh (build/bin) and Instant Meshes (PyPI pyinstantmeshes, pure quad,
# at the same quad count), both counted by the independent check
# ../shared/tools/quadcheck.py (inverted quads, scaled Jacobians against the
# target's normals). Instant Meshes and the check's packages go into a
# virtual environment under build/ made here: benchmark only, never a
# dependency of the project. Cases: the synthetic cube layouts, the shared
# data's layouts, the bundled examples, make-layout templates from 24
# farthest points on shared real shapes, the penguin control mesh.
#
# usage: scripts/compare-quads.sh [BIN_DIR] [OUT_DIR] [CASES]   (defaults: build/bin, build/compare-quads, all)
# CASES: names of the cases to run, space-separated (e.g. "homer cow"), as in the first column.
# Prints one line per case and model: quads, inverted, min / mean / 5th percentile scaled Jacobian,
# median / 90th percentile aspect ratio (scripts/bench/aspect_ratio.py: longer over shorter pair of
# opposite edges, which the scaled Jacobian does not see), seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin}
out=${2:-build/compare-quads}
only=${3:-}
data=../shared/data
check=../shared/tools/quadcheck.py
[ -x "$bin/quadmesh" ] || { echo "compare-quads: $bin/quadmesh not found (build first: scripts/build.sh build)" >&2; exit 2; }
[ -d "$data" ] && [ -f "$check" ] || { echo "compare-quads: needs $data and $check" >&2; exit 2; }
venv=build/bench-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q numpy scipy trimesh rtree pyinstantmeshes
fi
py="$venv/bin/python"
mkdir -p "$out"

quality() {  # OBJ TARGET -> "quads inverted min mean p05 aspect_p50 aspect_p90"
  echo "$("$py" "$check" "$1" "$2" | "$py" -c 'import json,sys; d=json.load(sys.stdin); print(d["quads"], d["inverted_quads"], "%.3f %.3f %.3f" % (d["min_sj"], d["mean_sj"], d["p05_sj"]))')" \
    "$("$py" scripts/bench/aspect_ratio.py "$1")"
}

wanted() { [ -z "$only" ] || [[ " $only " == *" $1 "* ]]; }

run_case() {  # NAME TARGET quadmesh-args...
  local name=$1 target=$2
  shift 2
  wanted "$name" || return 0
  local dir="$out/$name"
  rm -rf "$dir"
  local start end
  start=$(date +%s.%N)
  if ! "$bin/quadmesh" "$@" "$target" --time-limit 10 --out "$dir" >"$out/$name.log" 2>&1; then
    printf '%-28s %-14s failed: %s\n' "$name" quadmesh "$(tail -1 "$out/$name.log")"
    return
  fi
  end=$(date +%s.%N)
  local ours
  ours=$(quality "$dir/quads.obj" "$target")
  printf '%-28s %-14s %s %.1f\n' "$name" quadmesh "$ours" "$(awk "BEGIN { print $end - $start }")"
  local count=${ours%% *}
  local im_target=$target im_seconds
  if [ "${target##*.}" != obj ]; then  # Instant Meshes reads OBJ and PLY
    im_target="$out/$name-target.obj"
    "$py" -c 'import sys, trimesh; trimesh.load(sys.argv[1], process=False, force="mesh").export(sys.argv[2])' \
      "$target" "$im_target"
  fi
  im_seconds=$("$py" scripts/bench/instant_meshes.py "$im_target" "$count" "$out/$name-im.obj")
  printf '%-28s %-14s %s %s\n' "$name" instant-meshes "$(quality "$out/$name-im.obj" "$target")" "$im_seconds"
}

echo "case                         method         quads inverted min_sj mean_sj p05_sj aspect_p50 aspect_p90 seconds"
syn=$data/synthetic
for s in sphere_f5120_fps_s1 sphere_f1280_canonical_s0 sphere_f500_random_s5 bumpy_f5120_canonical_s0 \
         bumpy_f20480_fps_s3 ellipsoid_f2000_canonical_s0 ellipsoid_f8000_random_s2 \
         dumbbell_f5120_canonical_s0 dumbbell_f20480_fps_s4; do
  run_case "$s-cube" "$syn/$s/target.obj" --layout "$syn/$s/layout_cube.obj" --landmarks "$syn/$s/landmarks_cube.pinned"
done
alex=$data/github-7-AlexH-layout-embedding-optimization/data
run_case Cube "$alex/Cube/cube.obj" --layout "$alex/Cube/cube_layout.obj"
run_case Spot "$alex/Spot/spot.obj" --layout "$alex/Spot/spot_layout.obj"
run_case Bunny "$alex/Bunny/bunny.obj" --layout "$alex/Bunny/bunny_layout.obj" --fit-layout
objects=$data/github-odedstein-meshes/objects
run_case fish examples/fish/fish.obj --layout examples/fish/fish_layout.obj
run_case spot-control "$objects/spot/spot.obj" --layout "$objects/spot/spot_control_mesh.obj"
run_case hand examples/hand/hand.obj --layout examples/hand/hand_layout.obj
run_case hand-vulcan examples/hand/hand_vulcan.obj --layout examples/hand/hand_layout.obj \
  --landmarks examples/hand/hand_vulcan_landmarks.txt
# make-layout templates: 24 farthest points on shared real shapes, the
# layout made from them, then quad meshed with those landmarks.
common=$data/github-common-3d-test-models/data
for model in "homer $common/homer.obj" "cheburashka $common/cheburashka.obj" "spot-template $objects/spot/spot.obj" \
             "armadillo $objects/armadillo/armadillo.obj" "penguin $objects/penguin/penguin.obj" \
             "bunny-template $objects/bunny/bunny.obj" "cow $data/github-libigl-tutorial-data/cow.off" \
             "hand-closed $objects/hand/hand_closed.obj"; do
  set -- $model
  wanted "$1" || continue
  "$py" scripts/bench/farthest_points.py "$2" 24 "$out/$1-landmarks.txt"
  "$bin/make-layout" "$2" "$out/$1-landmarks.txt" --out "$out/$1-layout.obj" -q
  run_case "$1" "$2" --layout "$out/$1-layout.obj" --landmarks "$out/$1-landmarks.txt"
done
run_case penguin-control "$objects/penguin/penguin.obj" --layout "$objects/penguin/penguin_control_mesh.obj"
