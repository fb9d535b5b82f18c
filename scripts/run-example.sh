#!/usr/bin/env bash
# The main job on the bundled example: installs dependencies, builds, and
# quad-remeshes a hand (examples/hand, MIT) along a quad layout of palm, wrist
# and fingers: branch-and-bound embedding (at most 20 s), path smoothing,
# seamless parametrization, quad mesh.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
out=out/hand
# The PNG render needs an X display; xvfb-run (installed above) provides one.
display=()
if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then display=(xvfb-run -a); fi
"${display[@]}" build/bin/quadmesh --layout examples/hand/hand_layout.obj examples/hand/hand.obj --time-limit 20 \
  --out "$out"
echo "quad mesh in $(pwd)/$out: quads.obj, quads.vtp (ParaView), quads.glb (Blender, web viewers), quads.png, quads_quality.png, report.json"
