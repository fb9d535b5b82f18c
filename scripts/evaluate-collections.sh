#!/usr/bin/env bash
# The paper's collection experiment (Sec. 5.2) on the collections available
# here: for each, a template layout made from its first model by make-layout,
# embedded into every model by embed-collection. Prints each collection's
# aggregate line; docs/BENCHMARKS.md records the results.
# Usage: scripts/evaluate-collections.sh [OUT_DIR]   (env: TIME_LIMIT=300 JOBS=2 THREADS=1 COUNT=12)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/bin"
out=${1:-$root/out/collections}
data="$root/../shared/data/github-patr-schm-surface-maps/data/meshes"
time_limit=${TIME_LIMIT:-300} jobs=${JOBS:-2} threads=${THREADS:-1} count=${COUNT:-12}
mkdir -p "$out"

# NAME DIR: template from DIR's first model, then the whole collection.
run() {
  local name=$1 dir=$2
  local first
  first=$(ls "$dir/models" | head -1)
  first=${first%.*}
  local lm
  lm=$(ls "$dir/landmarks/$first".* | head -1)
  "$bin/make-layout" "$dir/models/$first".* "$lm" --out "$dir/template.obj" -q
  echo "== $name"
  local t0=$SECONDS
  "$bin/embed-collection" --layout "$dir/template.obj" --models-dir "$dir/models" --landmarks-dir "$dir/landmarks" \
    --time-limit "$time_limit" --jobs "$jobs" --threads "$threads" --quiet --out "$dir/run" || [ $? -eq 3 ]
  "$bin/embed-collection" --layout "$dir/template.obj" --models-dir "$dir/models" --landmarks-dir "$dir/landmarks" \
    --out "$dir/run" --gather || [ $? -eq 3 ]
  echo "wall time $((SECONDS - t0)) s"
}

# A real pair: two models with corresponding landmark files.
pair() {
  local dir=$1 a=$2 b=$3 src=$4
  mkdir -p "$dir/models" "$dir/landmarks"
  cp "$src/input0.obj" "$dir/models/$a.obj"; cp "$src/landmarks0.txt" "$dir/landmarks/$a.txt"
  cp "$src/input1.obj" "$dir/models/$b.obj"; cp "$src/landmarks1.txt" "$dir/landmarks/$b.txt"
}

c="$out/spot-deformed"
[ -d "$c/models" ] || "$bin/make-collection" "$data/spot/spot.obj" "$data/spot/spot_shrec07.pinned" --count "$count" --seed 1 --out "$c" > /dev/null
run "spot, smooth deformations, SHREC'07 four-legged landmarks (21)" "$c"

c="$out/spot-noisy"
[ -d "$c/models" ] || "$bin/make-collection" "$data/spot/spot.obj" "$data/spot/spot_shrec07.pinned" --count "$count" --seed 101 \
  --landmark-noise 4 --out "$c" > /dev/null
run "spot, deformations, landmarks moved 4 random edges" "$c"

c="$out/cat-noisy"
[ -d "$c/models" ] || "$bin/make-collection" "$data/yang2020/cat_horse/input0.obj" "$data/yang2020/cat_horse/landmarks0.txt" \
  --count "$count" --seed 201 --landmark-noise 4 --out "$c" > /dev/null
run "cat, deformations, 17 landmarks moved 4 random edges" "$c"

c="$out/rabbit-noisy"
[ -d "$c/models" ] || "$bin/make-collection" "$data/yang2020/rabbit12-15/input0.obj" "$data/yang2020/rabbit12-15/landmarks0.txt" \
  --count "$count" --seed 301 --landmark-noise 4 --out "$c" > /dev/null
run "rabbit, deformations, 12 landmarks moved 4 random edges" "$c"

c="$out/cat-horse"
[ -d "$c/models" ] || pair "$c" a_cat b_horse "$data/yang2020/cat_horse"
run "cat and horse (yang2020), 17 corresponding landmarks" "$c"

c="$out/rabbits"
[ -d "$c/models" ] || pair "$c" a_rabbit12 b_rabbit15 "$data/yang2020/rabbit12-15"
run "two rabbits (yang2020), 12 corresponding landmarks" "$c"

c="$out/hand-vulcan"
if [ ! -d "$c/models" ]; then
  mkdir -p "$c/models" "$c/landmarks"
  for f in "$data"/hand/hand_vulcan_*.pinned; do
    n=$(basename "$f" .pinned)
    ln -s "$data/hand/hand_vulcan.obj" "$c/models/$n.obj"
    cp "$f" "$c/landmarks/$n.pinned"
  done
fi
run "hand, 6 fingertip landmark sets (5 each) on one mesh" "$c"
