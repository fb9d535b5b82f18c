#!/usr/bin/env bash
# Runs apps/collection/Snakefile on a small collection (three deformed copies
# of the bundled fish with its layout) and checks that every model got a
# status, the summary lists all three as embedded, and that embed-collection
# itself then finds nothing left to do (one output layout for both).
# Usage: snakemake_workflow.sh SNAKEMAKE BIN_DIR SOURCE_DIR
set -euo pipefail
snakemake=$1 bin=$2 src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fish="$src/examples/fish"
"$bin/make-collection" "$fish/fish.obj" "$fish/fish_layout.obj" --count 3 --seed 2 --out "$work/c" > /dev/null
cd "$work"
# 10 s per model: under the sanitizers, with two jobs and other tests
# running, 3 s left the greedy start of two fish without an incumbent.
"$snakemake" -s "$src/apps/collection/Snakefile" --cores 2 --quiet --config layout="$fish/fish_layout.obj" \
  models="$work/c/models" landmarks="$work/c/landmarks" out="$work/run" bin="$bin" time_limit=10
for k in 0 1 2; do
  test -f "$work/run/status/fish_$k.json" || { echo "no status for fish_$k"; exit 1; }
done
rows=$(tail -n +2 "$work/run/summary.csv" | wc -l)
ok=$(tail -n +2 "$work/run/summary.csv" | cut -d, -f2 | grep -c '^ok$' || true)
[ "$rows" -eq 3 ] || { echo "summary has $rows rows, expected 3"; exit 1; }
[ "$ok" -eq 3 ] || { cat "$work/run/summary.csv"; echo "$ok of 3 models ok"; exit 1; }
test -s "$work/run/summary.png"
again=$("$bin/embed-collection" --layout "$fish/fish_layout.obj" --models-dir "$work/c/models" \
  --landmarks-dir "$work/c/landmarks" --out "$work/run" 2>&1)
echo "$again" | grep -q "0 models run, 3 already finished" || { echo "$again"; exit 1; }
echo "snakemake workflow: 3 of 3 models embedded"
