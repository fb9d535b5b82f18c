"""embed from Python: the command line's results, several mesh forms, and
properties of the returned arrays checked independently."""
import inspect
import re

import numpy as np
import pytest
import trimesh

import layout_embedding as le

from conftest import FISH, SPHERE, app_report, run_app, shared


def path_lengths(e):
    return np.array([np.linalg.norm(np.diff(p.points, axis=0), axis=1).sum() for p in e.paths])


def test_version_matches_the_cmake_project():
    text = (FISH.parents[1] / "CMakeLists.txt").read_text()
    assert f"project(layout_embedding VERSION {le.__version__} " in text


def test_default_time_limit_is_the_command_lines():
    help_text = run_app("embed", "--help").stdout
    default = re.search(r"--time-limit \S*=(\S+)", help_text).group(1)
    assert float(default) == le.DEFAULT_TIME_LIMIT_S
    for call in (le.embed, le.quadmesh, le.crossparam):
        assert inspect.signature(call).parameters["time_limit"].default == le.DEFAULT_TIME_LIMIT_S


def test_same_cost_and_bounds_as_the_command_line(tmp_path):
    # Random landmarks: the lower bound stays below the cost.
    case = shared(SPHERE.parent / "sphere_f500_random_s5")
    layout, target, landmarks = case / "layout_cube.obj", case / "target.obj", case / "landmarks_cube.vts"
    report = app_report("embed", tmp_path / "cli", layout, target, "--landmarks", landmarks, "--threads", "1")
    e = le.embed(layout, target, landmarks=landmarks, threads=1)
    assert e.complete and report["complete"]
    assert e.lower_bound < e.cost
    assert e.cost == pytest.approx(report["cost"], rel=1e-12)
    assert e.lower_bound == pytest.approx(report["lower_bound"], rel=1e-12)
    assert e.proven == report["proven"]
    assert list(e.insertion_sequence) == report["insertion_sequence"]
    assert list(e.landmarks) == report["landmarks"]
    assert len(e.faces) == report["refined_target"]["faces"]
    assert len(e.bound_events) == len(report["bound_events"])


def test_greedy_matches_the_command_line_on_the_fish(tmp_path):
    layout, target = FISH / "fish_layout.obj", FISH / "fish.obj"
    report = app_report("embed", tmp_path / "cli", layout, target, "--algo", "praun")
    e = le.embed(layout, target, algo="praun")
    assert e.cost == pytest.approx(report["cost"], rel=1e-12)
    assert e.lower_bound is None and len(e.bound_events) == 0


def test_snap_chooses_the_points_the_command_line_does(tmp_path):
    # The fish's control mesh lies off the surface: auto takes its limit
    # points, and so landmarks other than its vertices'.
    layout, target = FISH / "fish_layout.obj", FISH / "fish.obj"
    for snap, snapped_from in (("auto", "limit points"), ("vertices", "layout vertices")):
        report = app_report("embed", tmp_path / snap, layout, target, "--algo", "kraevoy", "--snap", snap)
        assert report["inputs"]["snapped_from"] == snapped_from
        assert list(le.embed(layout, target, algo="kraevoy", snap=snap).landmarks) == report["landmarks"]
    assert le.embed(layout, target, algo="kraevoy").landmarks.tolist() != report["landmarks"]


def test_arrays_trimesh_and_paths_give_the_same_embedding():
    layout_path, target_path = FISH / "fish_layout.obj", FISH / "fish.obj"
    from_path = le.embed(layout_path, target_path, algo="schreiner")
    v, f = le.read_mesh(target_path)
    lv, lf = le.read_mesh(layout_path)
    from_tuple = le.embed((lv, lf.tolist() if isinstance(lf, np.ndarray) else lf), (v, f), algo="schreiner")
    tm = trimesh.Trimesh(v, f, process=False)  # process=False keeps the vertex order
    from_trimesh = le.embed((lv, lf), tm, algo="schreiner")
    for e in (from_tuple, from_trimesh):
        assert e.cost == from_path.cost
        assert np.array_equal(e.faces, from_path.faces)


def test_the_returned_arrays_describe_the_embedding():
    layout_path, target_path = FISH / "fish_layout.obj", FISH / "fish.obj"
    v, f = le.read_mesh(target_path)
    lv, lf = le.read_mesh(layout_path)
    e = le.embed((lv, lf), (v, f), algo="schreiner")
    assert e.complete and e.reason == "" and e.interrupted is None
    # Refinement appends vertices; the original ones keep index and position.
    assert e.vertices.dtype == np.float64 and e.vertices.shape[1] == 3
    assert np.array_equal(e.vertices[: len(v)], v)
    assert e.faces.shape[1] == 3 and e.faces.max() < len(e.vertices)
    # The cost is the total length of the paths, measured here from their points.
    assert path_lengths(e).sum() == pytest.approx(e.cost, rel=1e-9)
    # Every path joins the landmarks of its layout edge, along mesh vertices.
    assert len(e.paths) == len(e.layout_edges)
    for (a, b), p in zip(e.layout_edges, e.paths):
        assert p.vertex_ids[0] == e.landmarks[a] and p.vertex_ids[-1] == e.landmarks[b]
        assert np.array_equal(p.points, e.vertices[p.vertex_ids])
    # Every refined face lies in a patch; every layout face has one, and the
    # patch areas add up to the surface area.
    num_layout_faces = len(lf)
    assert set(np.unique(e.face_patch)) == set(range(num_layout_faces))
    tri = e.vertices[e.faces]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    original = trimesh.Trimesh(v, f, process=False).area
    assert area.sum() == pytest.approx(original, rel=1e-9)


def test_landmarks_as_ids_equal_the_landmark_file():
    layout, target = shared(SPHERE / "layout_cube.obj"), SPHERE / "target.obj"
    ids = [int(line.split()[0]) for line in (SPHERE / "landmarks_cube.vts").read_text().split("\n") if line.strip()]
    a = le.embed(layout, target, landmarks=SPHERE / "landmarks_cube.vts", algo="greedy")
    b = le.embed(layout, target, landmarks=np.array(ids), algo="greedy")
    assert list(a.landmarks) == ids and list(b.landmarks) == ids
    assert a.cost == b.cost


def test_smooth_shortens_no_path_count_and_keeps_the_landmarks():
    e = le.embed(FISH / "fish_layout.obj", FISH / "fish.obj", algo="schreiner", smooth=True)
    s = e.details["smoothing"]
    assert s["length_after"] == pytest.approx(path_lengths(e).sum(), rel=1e-9)
    for (a, b), p in zip(e.layout_edges, e.paths):
        assert p.vertex_ids[0] == e.landmarks[a] and p.vertex_ids[-1] == e.landmarks[b]
