#!/usr/bin/env bash
# Writes the example's embedding.glb (embed), quads.glb (quadmesh) and the
# textured previews (crossparam, the fish onto itself) and checks them all
# with the Khronos validator.
# Usage: gltf_validator.sh EMBED_EXE QUADMESH_EXE CROSSPARAM_EXE SOURCE_DIR NODE_MODULES_DIR
set -euo pipefail
embed=$1 quadmesh=$2 crossparam=$3 src=$4 modules=$5
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fish="$src/examples/fish"
"$embed" "$fish/fish_layout.obj" "$fish/fish.obj" --algo kraevoy -q --out "$out/e" 2>/dev/null
env -u DISPLAY "$quadmesh" --layout "$fish/fish_layout.obj" "$fish/fish.obj" --algo kraevoy -q --out "$out/q" 2>/dev/null
env -u DISPLAY "$crossparam" --layout "$fish/fish_layout.obj" "$fish/fish.obj" "$fish/fish.obj" --algo kraevoy \
  --preview -q --out "$out/c" 2>/dev/null
for glb in "$out/e/embedding.glb" "$out/q/quads.glb" "$out/c/a_textured.glb" "$out/c/b_textured.glb"; do
  NODE_PATH="$modules" node "$src/tests/apps/validate_gltf.js" "$glb"
done
