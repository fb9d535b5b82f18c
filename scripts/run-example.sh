#!/usr/bin/env bash
# The main job on the bundled example: installs dependencies, builds, embeds
# the fish layout (Keenan Crane's Blub, public domain) into its mesh.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
out=out/fish
build/bin/embed examples/fish/fish_layout.obj examples/fish/fish.obj --time-limit 20 --out "$out"
echo "outputs in $(pwd)/$out (open paths.vtp / patches.vtp in ParaView, embedding.glb in Blender)"
