#!/usr/bin/env bash
# Writes the example's embedding.glb (embed) and quads.glb (quadmesh) and
# checks both with the Khronos validator.
# Usage: gltf_validator.sh EMBED_EXE QUADMESH_EXE SOURCE_DIR NODE_MODULES_DIR
set -euo pipefail
embed=$1 quadmesh=$2 src=$3 modules=$4
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$embed" "$src/examples/fish/fish_layout.obj" "$src/examples/fish/fish.obj" --algo kraevoy -q --out "$out/e" 2>/dev/null
env -u DISPLAY "$quadmesh" --layout "$src/examples/fish/fish_layout.obj" "$src/examples/fish/fish.obj" --algo kraevoy -q \
  --out "$out/q" 2>/dev/null
NODE_PATH="$modules" node "$src/tests/apps/validate_gltf.js" "$out/e/embedding.glb"
NODE_PATH="$modules" node "$src/tests/apps/validate_gltf.js" "$out/q/quads.glb"
