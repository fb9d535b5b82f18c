#!/usr/bin/env bash
# Under a virtual X server, quadmesh renders quads.png, crossparam --preview
# renders preview.png and distortion.png (1600 x 900) and embed renders
# paths.png, and their reports say so. (The pixels of distortion.png are
# tested in tests/io/test_distortion_image.cpp.)
# Usage: render_outputs.sh XVFB_RUN QUADMESH_EXE CROSSPARAM_EXE SOURCE_DIR EMBED_EXE
set -euo pipefail
xvfb=$1 quadmesh=$2 crossparam=$3 src=$4 embed=$5
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fish="$src/examples/fish"
"$xvfb" -a "$quadmesh" --layout "$fish/fish_layout.obj" "$fish/fish.obj" --algo kraevoy -q --out "$out/q" 2>/dev/null
"$xvfb" -a "$crossparam" --layout "$fish/fish_layout.obj" "$fish/fish.obj" "$fish/fish.obj" --algo kraevoy --preview \
  -q --out "$out/c" 2>/dev/null
"$xvfb" -a "$embed" "$fish/fish_layout.obj" "$fish/fish.obj" --algo kraevoy -q --out "$out/e" 2>/dev/null
# A PNG starts with its 8-byte signature.
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
is_png "$out/q/quads.png"
is_png "$out/c/preview.png"
grep -q '"rendered_png": true' "$out/q/report.json"
grep -q '"rendered_png": true' "$out/c/report.json"
is_png "$out/c/distortion.png"
# Width and height: big-endian words at bytes 16 and 20 (the IHDR chunk).
[ "$(od -An -tu1 -j16 -N8 "$out/c/distortion.png" | tr -s ' ' | sed 's/^ //;s/ $//')" = "0 0 6 64 0 0 3 132" ]
grep -q '"rendered_distortion_png": true' "$out/c/report.json"
is_png "$out/e/paths.png"
grep -q '"rendered_png": true' "$out/e/report.json"
