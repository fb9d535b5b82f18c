"""read_mesh, write_obj and make_layout: the apps' readers and writers."""
import numpy as np
import trimesh

import layout_embedding as le

from conftest import FISH, SPHERE, run_app, shared


def test_read_mesh_agrees_with_trimesh():
    v, f = le.read_mesh(FISH / "fish.obj")
    t = trimesh.load(FISH / "fish.obj", process=False, maintain_order=True)
    assert v.dtype == np.float64 and f.dtype == np.int32
    assert np.allclose(v, t.vertices, atol=1e-12) and np.array_equal(f, t.faces)


def test_write_obj_round_trips_exactly(tmp_path):
    v, f = le.read_mesh(FISH / "fish.obj")
    le.write_obj(tmp_path / "copy.obj", (v, f))
    v2, f2 = le.read_mesh(tmp_path / "copy.obj")
    assert np.array_equal(v, v2) and np.array_equal(f, f2)


def test_write_obj_writes_quads(tmp_path):
    hand = FISH.parent / "hand"
    q = le.quadmesh(hand / "hand_layout.obj", hand / "hand.obj", threads=1, faces=400, smooth=False, relax=False)
    le.write_obj(tmp_path / "quads.obj", q)
    v, f = le.read_mesh(tmp_path / "quads.obj")
    assert np.array_equal(f, q.quads) and np.array_equal(v, q.vertices)


def test_write_obj_refuses_bad_arrays(tmp_path):
    v, f = le.read_mesh(FISH / "fish.obj")
    bad = f.copy()
    bad[2, 1] = len(v)
    try:
        le.write_obj(tmp_path / "bad.obj", (v, bad))
    except ValueError as e:
        assert "bad.obj" in str(e)
    else:
        raise AssertionError("write_obj accepted an out-of-range index")
    assert not (tmp_path / "bad.obj").exists()


def test_make_layout_equals_the_command_line(tmp_path):
    target = shared(SPHERE / "target.obj")
    landmarks = SPHERE / "landmarks_cube.vts"
    run_app("make-layout", target, landmarks, "--out", tmp_path / "layout.obj", "--quiet")
    cli_v, cli_f = le.read_mesh(tmp_path / "layout.obj")
    ids = [int(l.split()[0]) for l in landmarks.read_text().splitlines() if l.strip()]
    v, f = le.make_layout(target, ids)
    assert np.array_equal(v, cli_v) and np.array_equal(f, cli_f)
    assert np.array_equal(v, le.read_mesh(target)[0][ids])
