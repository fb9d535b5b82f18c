"""The scripts in examples/python run and write what they say."""
import re
import subprocess
import sys

import numpy as np

import layout_embedding as le

from conftest import ROOT, SHARED, shared

EXAMPLES = ROOT / "examples" / "python"


def run_example(name, *args):
    proc = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_the_hand_is_quad_meshed_without_inverted_quads(tmp_path):
    out = run_example("quadmesh_hand.py", tmp_path)
    quads, patches, flipped = map(int, re.search(r"(\d+) quads in (\d+) patches, .*, (\d+) flipped", out).groups())
    layout_faces = len(le.read_mesh(ROOT / "examples" / "hand" / "hand_layout.obj")[1])
    assert patches == layout_faces
    # The lead's hand has no inverted quad (tests/quad checks it too).
    assert flipped == 0
    v, f = le.read_mesh(tmp_path / "quads.obj")
    assert f.shape == (quads, 4) and f.max() < len(v)


def test_texture_coordinates_follow_the_map(tmp_path):
    data = shared(SHARED)
    run_example("texture_transfer.py", data, tmp_path)
    a = data / "synthetic" / "sphere_f1280_canonical_s0"
    b = data / "synthetic" / "ellipsoid_f2000_canonical_s0"

    def uv(path):
        return np.array([l.split()[1:3] for l in path.read_text().splitlines() if l.startswith("vt ")], float)

    def ids(path):
        return [int(l.split()[0]) for l in path.read_text().splitlines() if l.strip()]

    uv_a, uv_b = uv(tmp_path / "a_textured.obj"), uv(tmp_path / "b_textured.obj")
    # B's own vertices and faces, exactly, with one coordinate pair per vertex.
    vb, fb = le.read_mesh(b / "target.obj")
    v, f = le.read_mesh(tmp_path / "b_textured.obj")
    assert np.array_equal(v, vb) and np.array_equal(f, fb)
    assert len(uv_b) == len(vb)
    assert ((uv_b >= 0) & (uv_b <= 1)).all()
    # Landmarks map onto landmarks, so they carry the same coordinates.
    ids_a, ids_b = ids(a / "landmarks_cube.vts"), ids(b / "landmarks_cube.vts")
    assert np.allclose(uv_b[ids_b], uv_a[ids_a], atol=1e-9)
    assert (tmp_path / "map.txt").stat().st_size > 0
