"""Texture transfer between two models through one layout: texture
coordinates made on A (a spherical projection) carried to B by the map,
written as OBJ files with vt records.

    python examples/python/texture_transfer.py [SHARED_DATA] [OUT_DIR]

Uses a sphere and an ellipsoid of the shared test data (synthetic/), with the
cube layout and landmark files that come with them.
"""
import sys
from pathlib import Path

import numpy as np

import layout_embedding as le

root = Path(__file__).resolve().parents[2]
data = Path(sys.argv[1] if len(sys.argv) > 1 else root.parent / "shared" / "data") / "synthetic"
out = Path(sys.argv[2] if len(sys.argv) > 2 else "out/python-transfer")
out.mkdir(parents=True, exist_ok=True)
A, B = data / "sphere_f1280_canonical_s0", data / "ellipsoid_f2000_canonical_s0"

m = le.crossparam(A / "layout_cube.obj", A / "target.obj", B / "target.obj",
                  landmarks_a=A / "landmarks_cube.vts", landmarks_b=B / "landmarks_cube.vts")
print(f"map: {m.flipped_triangles} flipped triangles, mean conformal ratio A->B "
      f"{m.distortion_a_to_b['mean_conformal_ratio']:.3f}")


def spherical_uv(points):
    p = points - points.mean(axis=0)
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return np.stack([0.5 + np.arctan2(p[:, 1], p[:, 0]) / (2 * np.pi), 0.5 + np.arcsin(p[:, 2]) / np.pi], axis=1)


def write_textured_obj(path, vertices, faces, uv):
    # 17 significant digits give back the same doubles (numpy 2's repr of
    # its scalars, "np.float64(...)", is no OBJ number).
    with open(path, "w") as f:
        f.writelines(f"v {x:.17g} {y:.17g} {z:.17g}\n" for x, y, z in vertices)
        f.writelines(f"vt {s:.17g} {t:.17g}\n" for s, t in uv)
        f.writelines("f " + " ".join(f"{i + 1}/{i + 1}" for i in face) + "\n" for face in faces)


va, fa = le.read_mesh(A / "target.obj")
vb, fb = le.read_mesh(B / "target.obj")
uv_a = spherical_uv(va)
# Each vertex of B takes the texture coordinates at its image on A,
# interpolated in the face of A it lands in.
faces_on_a, bary = m.surface_points("b_to_a")
uv_b = np.einsum("nk,nkd->nd", bary, uv_a[fa[faces_on_a]])
write_textured_obj(out / "a_textured.obj", va, fa, uv_a)
write_textured_obj(out / "b_textured.obj", vb, fb, uv_b)
m.save(out / "map.txt")
print(f"wrote {out}/a_textured.obj, b_textured.obj, map.txt")
