"""Quad-remesh the bundled hand (examples/hand) from trimesh arrays along its
78-quad layout of palm, wrist and fingers, and write quads.obj: what
scripts/run-example.sh does with the quadmesh command.

    python examples/python/quadmesh_hand.py [OUT_DIR]
"""
import sys
from pathlib import Path

import numpy as np
import trimesh

import layout_embedding as le

hand = Path(__file__).resolve().parents[1] / "hand"
out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/python-hand")
out.mkdir(parents=True, exist_ok=True)

# process=False and maintain_order=True keep trimesh from merging,
# splitting or reordering vertices: the surface must stay one closed mesh,
# and vertex ids must match the file's.
target = trimesh.load(hand / "hand.obj", process=False, maintain_order=True)
layout = le.read_mesh(hand / "hand_layout.obj")

# The same 20 s limit on branch-and-bound as run-example.sh.
q = le.quadmesh(layout, target, time_limit=20, progress=lambda s: print(
    f"  UB {s['upper_bound']:.4f}  LB {s['lower_bound']:.4f}  gap {100 * s['gap']:.2f}%", file=sys.stderr))
print(f"{len(q.quads)} quads in {q.quality['patch_count']} patches, min scaled Jacobian "
      f"{q.quality['min_scaled_jacobian']:.3f}, {q.quality['flipped_quads']} flipped, "
      f"embedding cost {q.embedding['cost']:.4f} (gap {100 * (q.embedding['gap'] or 0):.2f}%)")
le.write_obj(out / "quads.obj", q)

# Back into trimesh (triangulated) for anything else, e.g. its area.
tris = np.concatenate([q.quads[:, [0, 1, 2]], q.quads[:, [0, 2, 3]]])
print(f"area {trimesh.Trimesh(q.vertices, tris, process=False).area:.4f} (target {target.area:.4f})")
print(f"wrote {out / 'quads.obj'}")
