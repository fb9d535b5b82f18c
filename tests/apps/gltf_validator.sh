#!/usr/bin/env bash
# Writes the example's embedding.glb and checks it with the Khronos validator.
# Usage: gltf_validator.sh EMBED_EXE SOURCE_DIR NODE_MODULES_DIR
set -euo pipefail
embed=$1 src=$2 modules=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$embed" "$src/examples/fish/fish_layout.obj" "$src/examples/fish/fish.obj" --algo kraevoy -q --out "$out/o" 2>/dev/null
NODE_PATH="$modules" node "$src/tests/apps/validate_gltf.js" "$out/o/embedding.glb"
