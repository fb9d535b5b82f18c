#!/usr/bin/env bash
# embed-bench --mode map on a data folder holding only spot: the
# make-collection pair runs (a row of figures: no flips, near-conformal, and
# its error against the true map), every other pair gets a "skipped" line
# naming its missing file, and the run exits 0.
# Usage: bench_map_pairs.sh EMBED_BENCH_EXE SHARED_DATA
set -euo pipefail
bench=$1 shared=$2
data=$(mktemp -d)
trap 'rm -rf "$data"' EXIT
mkdir -p "$data/github-patr-schm-surface-maps/data/meshes"
ln -s "$shared/github-patr-schm-surface-maps/data/meshes/spot" "$data/github-patr-schm-surface-maps/data/meshes/spot"
out=$("$bench" --mode map --data "$data")
echo "$out"
[ "$(grep -c 'skipped: .* not found' <<<"$out")" -eq 6 ]
grep -q "yang2020 cat -> horse (make-layout) *skipped: $data/github-patr-schm-surface-maps/data/meshes/yang2020/cat_horse/input0.obj not found" <<<"$out"
# pair name, embed_s, map_s, flips both ways, mean and max conformal both ways, area, SD, the map kept
row=$(grep '^spot -> spot_1 (make-collection, make-layout)' <<<"$out")
read -r -a f <<<"${row#*make-layout) }"
[ "${#f[@]}" -eq 11 ]
{ [ "${f[10]}" = tutte ] || [ "${f[10]}" = optimized ]; }
[ "${f[2]}" -eq 0 ] && [ "${f[3]}" -eq 0 ]
awk -v ab="${f[4]}" -v ba="${f[6]}" 'BEGIN { exit !(ab >= 1 && ab < 1.5 && ba >= 1 && ba < 1.5) }'
grep -q 'A -> B against the true map: mean [0-9.]*%' <<<"$out"
