#!/usr/bin/env bash
# quadmesh under a virtual X server renders quads.png and says so in the report.
# Usage: quadmesh_render.sh XVFB_RUN QUADMESH_EXE SOURCE_DIR
set -euo pipefail
xvfb=$1 quadmesh=$2 src=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$xvfb" -a "$quadmesh" --layout "$src/examples/fish/fish_layout.obj" "$src/examples/fish/fish.obj" --algo kraevoy -q \
  --out "$out/q" 2>/dev/null
# A PNG starts with its 8-byte signature.
[ "$(head -c 8 "$out/q/quads.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]
grep -q '"rendered_png": true' "$out/q/report.json"
